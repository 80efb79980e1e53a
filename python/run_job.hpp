// A job run from Python as a Python call should behave (issue 25; docs/python.md,
// "Ctrl-C and progress"): the job runs on a worker thread with the GIL released,
// while the calling thread (Python's main thread, where signals are handled) polls
// every 50 ms: it passes the solver's iterations to the `progress` callable, and on
// Ctrl-C (or an exception from the callable) sets the job's cancel flag
// (estimation/toolkit/job_control.hpp), waits for the job to stop at its next iteration or
// sample, and raises the KeyboardInterrupt (or the callable's exception).
#pragma once

#include <pybind11/pybind11.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "estimation/toolkit/job_control.hpp"

namespace aerofit::python {

namespace py = pybind11;

template <typename F>
auto RunJob(const py::object& progress, F job) -> decltype(job()) {
  using R = decltype(job());
  estimation::JobControl control;
  std::mutex mutex;
  std::condition_variable wake;
  std::vector<estimation::ProgressEvent> events;
  bool done = false;
  if (!progress.is_none())
    control.progress = [&](const estimation::ProgressEvent& e) {
      std::lock_guard<std::mutex> lock(mutex);
      events.push_back(e);
    };
  estimation::JobControlScope scope(&control);
  std::optional<R> result;
  std::exception_ptr error;
  std::optional<py::error_already_set> python_error;
  std::thread worker([&] {
    try {
      result.emplace(job());
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
    wake.notify_all();
  });
  for (;;) {
    std::vector<estimation::ProgressEvent> batch;
    bool finished = false;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mutex);
      wake.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; });
      finished = done;
      batch.swap(events);
    }
    if (!python_error) {
      try {
        for (const estimation::ProgressEvent& e : batch)
          progress(py::arg("stage") = e.stage, py::arg("iteration") = e.iteration,
                   py::arg("cost") = e.cost, py::arg("gradient") = e.gradient_max_norm);
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      } catch (py::error_already_set& e) {
        python_error.emplace(std::move(e));
        control.cancel = true;
      }
    }
    if (finished) break;
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (python_error) throw *python_error;
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

}  // namespace aerofit::python
