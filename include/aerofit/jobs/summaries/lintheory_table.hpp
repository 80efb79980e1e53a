// The linear-theory results as files and text: the Table VII-shaped CSV, the JSON
// with every value's 1-sigma and note, and the readable table.
#pragma once

#include <string>
#include <vector>

#include "aerofit/data/fit_case.hpp"
#include "aerofit/estimation/linear/linear_reduction.hpp"

namespace aerofit::jobs {

std::string LintheoryCsv(const std::vector<estimation::LinearReduction>& shots);
std::string LintheoryJson(const data::FitCase& c,
                          const std::vector<estimation::LinearReduction>& shots,
                          const std::string& time_utc);
std::string LintheoryText(const std::vector<estimation::LinearReduction>& shots);

}  // namespace aerofit::jobs
