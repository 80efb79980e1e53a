#include "data/flight_case_exclusions.hpp"

#include "aerofit/data/flight_data.hpp"
#include "aerofit/data/numbers.hpp"

namespace aerofit::data::flight_case_exclusions {

void ReadExclusions(const YamlMap& item, const FlightCase& c, FlightCaseFlight* flight) {
  if (!item.Has("exclude")) return;
  const YAML::Node list = item.node()["exclude"];
  if (!list.IsSequence() || list.size() == 0)
    item.Fail("exclude",
              "expected a list of spans (- {channel: p_pa, from_s: A, to_s: B, why: TEXT})");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap e(item.file(), list[i], item.KeyPath("exclude") + "[" + std::to_string(i) + "]",
                    item.LineOf("exclude"));
    e.CheckKeys({"channel", "from_s", "to_s", "why"});
    FlightCaseFlight::Exclusion x;
    x.line = e.line();
    const std::string name = e.String("channel");
    double to_si = 1.0;
    if (!FlightChannelFromName(name, &x.channel, &to_si))
      e.Fail("channel", UnknownFlightChannelMessage(name));
    if (!c.fitted[x.channel])
      e.Fail("channel", name + " is not fitted in this case (no sigmas." + name +
                            "): only a fitted channel's rows can be excluded");
    x.from_s = e.Number("from_s");
    x.to_s = e.Number("to_s");
    if (!(x.to_s > x.from_s)) e.Fail("to_s", "must be later than from_s");
    x.why = e.String("why");
    if (x.why.find_first_not_of(" \t") == std::string::npos)
      e.Fail("why", "say why these rows are not fitted: the reason is part of the result");
    for (const FlightDataRow& row : flight->data.rows)
      if (row.t_s >= x.from_s && row.t_s <= x.to_s && row.present[x.channel]) ++x.rows;
    if (x.rows == 0)
      e.Fail("from_s", "flight " + flight->id + ": no " + name + " value between " +
                           FormatExact(x.from_s) + " and " + FormatExact(x.to_s) + " s");
    flight->exclusions.push_back(std::move(x));
  }
}

}  // namespace aerofit::data::flight_case_exclusions
