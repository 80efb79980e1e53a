#include "jobs/disperse_mpi.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

#include "aerofit/data/input_error.hpp"
#include "aerofit/jobs/job_error.hpp"

namespace aerofit::jobs {
namespace {

constexpr int kOk = 0, kFailed = 1, kBadInput = 2;

// FNV-1a, 64 bits: enough to tell two ranks' inputs apart (not a security hash).
void Hash(std::uint64_t* h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) {
    *h ^= p[k];
    *h *= 0x100000001b3ULL;
  }
}

// What a rank read and was asked: every input file's bytes, and the study's size and
// seed (the ranks must agree on the command line too).
std::uint64_t InputsHash(const DisperseInputs& in, const DisperseOptions& o) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const std::string& f : in.files) {
    std::ifstream file(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(file)),
                            std::istreambuf_iterator<char>());
    const std::uint64_t n = bytes.size();
    Hash(&h, &n, sizeof n);
    Hash(&h, bytes.data(), bytes.size());
  }
  const std::int64_t numbers[] = {o.samples, static_cast<std::int64_t>(o.seed), o.sample_files};
  Hash(&h, numbers, sizeof numbers);
  return h;
}

class World {
 public:
  World() {
    int provided = 0;
    // The ranks' own threads (ParallelFor) never call MPI.
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~World() { MPI_Finalize(); }
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

  // Every rank's status; the first rank's that is not ok, with its message, on every
  // rank ({kOk, ""} when all are ok).
  std::pair<int, std::string> Agree(int status, const std::string& message) const {
    std::vector<int> all(static_cast<std::size_t>(size_));
    MPI_Allgather(&status, 1, MPI_INT, all.data(), 1, MPI_INT, MPI_COMM_WORLD);
    int from = -1;
    for (int r = 0; r < size_ && from < 0; ++r)
      if (all[r] != kOk) from = r;
    if (from < 0) return {kOk, ""};
    std::string text = rank_ == from ? message : "";
    int n = static_cast<int>(text.size());
    MPI_Bcast(&n, 1, MPI_INT, from, MPI_COMM_WORLD);
    text.resize(static_cast<std::size_t>(n));
    MPI_Bcast(text.data(), n, MPI_CHAR, from, MPI_COMM_WORLD);
    if (size_ > 1)
      text = "rank " + std::to_string(from) + " of " + std::to_string(size_) + ": " + text;
    return {all[from], text};
  }

  // Each rank's `mine` on rank 0, in rank order (empty elsewhere).
  template <typename T>
  std::vector<std::vector<T>> Gather(const std::vector<T>& mine, MPI_Datatype type) const {
    int n = static_cast<int>(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(size_)),
        offsets(static_cast<std::size_t>(size_));
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<T> all;
    if (rank_ == 0) {
      int total = 0;
      for (int r = 0; r < size_; ++r) {
        offsets[r] = total;
        total += counts[r];
      }
      all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(mine.data(), n, type, all.data(), counts.data(), offsets.data(), type, 0,
                MPI_COMM_WORLD);
    std::vector<std::vector<T>> parts;
    if (rank_ == 0)
      for (int r = 0; r < size_; ++r)
        parts.emplace_back(all.begin() + offsets[r], all.begin() + offsets[r] + counts[r]);
    return parts;
  }

 private:
  int rank_ = 0, size_ = 1;
};

// Runs `f`; the exit status and message of what it threw.
template <typename F>
std::pair<int, std::string> Attempt(const F& f) {
  try {
    f();
    return {kOk, ""};
  } catch (const data::InputError& e) {
    return {kBadInput, e.what()};
  } catch (const JobError& e) {
    return {e.kind() == JobError::Kind::kBadInput ? kBadInput : kFailed, e.what()};
  } catch (const std::exception& e) {
    return {kFailed, e.what()};
  }
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) {
    for (char c : l) text += c == '\n' ? ' ' : c;
    text += '\n';
  }
  return text;
}

std::vector<std::string> Lines(const std::vector<char>& text) {
  std::vector<std::string> lines;
  std::string line;
  for (char c : text) {
    if (c == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line += c;
    }
  }
  return lines;
}

}  // namespace

bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

int DisperseOverMpi(const std::string& case_path, const std::string& from_dir,
                    const DisperseOptions& options,
                    const std::function<void(const DisperseInputs&)>& prepare,
                    const std::function<int(const DisperseRun&)>& finish, std::ostream& err) {
  World world;
  const auto report = [&](const std::pair<int, std::string>& e) {
    err << "aerofit: error: " << e.second << "\n";
    return e.first;
  };
  // 1. Every rank reads the study; any rank's bad input stops them all.
  DisperseInputs in;
  const auto read = Attempt([&] {
    in = ReadDisperseInputs(case_path, from_dir);
    prepare(in);
  });
  if (const auto e = world.Agree(read.first, read.second); e.first != kOk) return report(e);
  // 2. The same bytes on every rank (a node with another copy of the case or the fit
  //    would make another study).
  const std::uint64_t mine = InputsHash(in, options);
  std::vector<std::uint64_t> hashes(static_cast<std::size_t>(world.size()));
  MPI_Allgather(&mine, 1, MPI_UINT64_T, hashes.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD);
  for (int r = 1; r < world.size(); ++r)
    if (hashes[r] != hashes[0])
      return report({kBadInput, "rank " + std::to_string(r) + " of " +
                                    std::to_string(world.size()) +
                                    " read other inputs than rank 0 (the case, its data, the "
                                    "fit folder or the options differ): every rank must run "
                                    "the same study"});
  // 3. Each rank its contiguous range of the samples.
  const auto start = std::chrono::steady_clock::now();
  DisperseOptions part = options;
  const long n = options.samples, p = world.size(), r = world.rank();
  part.first_sample = static_cast<int>(n * r / p);
  part.count = static_cast<int>(n * (r + 1) / p) - part.first_sample;
  DisperseRun run;
  const auto flown = Attempt([&] { run = Disperse(in, part); });
  if (const auto e = world.Agree(flown.first, flown.second); e.first != kOk) return report(e);
  // 4. Rank 0 gathers the ranges in rank (= sample) order.
  const std::vector<std::vector<double>> packed = world.Gather(PackedSamples(run), MPI_DOUBLE);
  const std::string failures = Joined(run.failures);
  const std::vector<std::vector<char>> failed =
      world.Gather(std::vector<char>(failures.begin(), failures.end()), MPI_CHAR);
  std::pair<int, std::string> done{kOk, ""};
  int finish_status = kOk;
  if (world.rank() == 0) {
    done = Attempt([&] {
      for (int k = 1; k < world.size(); ++k) {
        const int count = static_cast<int>(n * (k + 1) / p - n * k / p);
        AppendPackedSamples(packed[k], count, Lines(failed[k]), &run);
      }
      run.wall_time_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      finish_status = finish(run);
    });
    if (done.first == kOk) done.first = finish_status;
  }
  // 5. Rank 0's outcome on every rank (finish printed its own errors).
  int status = done.first;
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (world.rank() == 0 && status != kOk && !done.second.empty())
    err << "aerofit: error: " << done.second << "\n";
  return status;
}

}  // namespace aerofit::jobs
