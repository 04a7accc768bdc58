#include "slosh/core/ensemble.hpp"

#include "slosh/core/quality.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace slosh::core {

std::uint64_t member_perturbation_seed(std::uint64_t seed, int member) {
  return member == 0 ? 0 : seed * std::uint64_t(kMaxMembers) + std::uint64_t(member);
}

namespace {

using Clock = std::chrono::steady_clock;

EnsembleMember member_of(int k, const RunResult& r) {
  EnsembleMember m;
  m.member = k;
  m.status = r.status;
  m.reason = r.reason;
  m.end_time = r.end_time;
  for (const ProbeSeries& s : r.probes) {
    m.probes.push_back(s.peak);
    m.elevation.push_back(s.elevation);
  }
  m.force_max_abs = r.force_max_abs;
  m.force_t_max = r.force_t_max;
  m.moment_ebp_max_abs = r.loads.moment_ebp_max_abs;
  m.moment_ibp_max_abs = r.loads.moment_ibp_max_abs;
  m.force = r.force;
  return m;
}

// The shares of the simulated span done by each member, reported as one Progress.
class ProgressBoard {
 public:
  ProgressBoard(int members, double t0, double t1, const RunControl& control)
      : fraction_(members, 0.0), steps_(members, 0), t0_(t0), t1_(t1), control_(control) {}

  void update(int k, double fraction, std::int64_t steps) {
    if (!control_.on_progress) return;
    std::lock_guard<std::mutex> lock(mutex_);
    fraction_[k] = fraction;
    steps_[k] = steps;
    Progress p;
    double sum = 0.0;
    for (double f : fraction_) sum += f;
    p.fraction = sum / double(fraction_.size());
    for (std::int64_t s : steps_) p.steps += s;
    p.sim_time = t0_ + p.fraction * (t1_ - t0_);  // the ensemble's share, in the record's time
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    p.steps_per_second = elapsed > 0.0 ? double(p.steps) / elapsed : 0.0;
    p.eta_seconds = p.fraction > 0.0 ? elapsed * (1.0 - p.fraction) / p.fraction : 0.0;
    control_.on_progress(p);
  }

 private:
  std::mutex mutex_;
  std::vector<double> fraction_;
  std::vector<std::int64_t> steps_;
  double t0_, t1_;  // s, the record's span
  const RunControl& control_;
  Clock::time_point start_ = Clock::now();
};

}  // namespace

RunResult run_ensemble(const SimParams& p, const GroundMotion& motion, const OutputSpec& output,
                       const EnsembleSpec& ensemble, const RunControl& control) {
  const Accelerogram& record = motion.horizontal;
  const Clock::time_point start = Clock::now();
  const int n = ensemble.members;
  std::vector<RunResult> results(n);
  std::vector<std::exception_ptr> errors(n);
  ProgressBoard board(n, record.start_time(), record.end_time(), control);
  std::atomic<int> next{0};
  auto work = [&] {
    for (int k = next.fetch_add(1); k < n; k = next.fetch_add(1)) {
      RunControl c;
      c.cancel = control.cancel;
      c.progress_interval = control.progress_interval;
      c.threads = 1;
      c.perturbation_seed = member_perturbation_seed(ensemble.seed, k);
      if (control.on_progress)
        c.on_progress = [&board, k](const Progress& pr) { board.update(k, pr.fraction, pr.steps); };
      OutputSpec o = output;
      if (k > 0) o.snapshot_times.clear();
      try {
        results[k] = run_sph(p, motion, o, c);
      } catch (...) {
        errors[k] = std::current_exception();
      }
      board.update(k, 1.0, results[k].diagnostics.steps);
    }
  };
  const int threads = std::clamp(control.threads, 1, n);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);

  RunResult out = std::move(results[0]);
  EnsembleResult e;
  e.members = n;
  e.seed = ensemble.seed;
  const std::size_t probes = out.probes.size();
  std::vector<std::vector<double>> maxima(probes), minima(probes);
  std::vector<double> force, ebp, ibp;
  e.member.push_back(member_of(0, out));
  for (int k = 1; k < n; ++k) e.member.push_back(member_of(k, results[k]));
  for (const EnsembleMember& m : e.member) {
    if (m.status != RunStatus::kSucceeded) continue;
    ++e.succeeded;
    for (std::size_t j = 0; j < probes; ++j) {
      maxima[j].push_back(m.probes[j].max);
      minima[j].push_back(m.probes[j].min);
    }
    force.push_back(m.force_max_abs);
    ebp.push_back(m.moment_ebp_max_abs);
    ibp.push_back(m.moment_ibp_max_abs);
  }
  for (std::size_t j = 0; j < probes; ++j) {
    e.probe_max.push_back(ensemble_stats(maxima[j]));
    e.probe_min.push_back(ensemble_stats(minima[j]));
  }
  e.force_max_abs = ensemble_stats(force);
  e.moment_ebp_max_abs = ensemble_stats(ebp);
  e.moment_ibp_max_abs = ensemble_stats(ibp);
  // the envelope over the members that succeeded (their series all have RunResult::time's
  // length)
  const std::size_t samples = out.time.size();
  e.elevation_low.assign(probes, std::vector<double>(samples, 0.0));
  e.elevation_high = e.elevation_low;
  e.force_low.assign(samples, 0.0);
  e.force_high.assign(samples, 0.0);
  bool first = true;
  for (const EnsembleMember& m : e.member) {
    if (m.status != RunStatus::kSucceeded || m.force.size() != samples) continue;
    for (std::size_t i = 0; i < samples; ++i) {
      e.force_low[i] = first ? m.force[i] : std::min(e.force_low[i], m.force[i]);
      e.force_high[i] = first ? m.force[i] : std::max(e.force_high[i], m.force[i]);
      for (std::size_t j = 0; j < probes; ++j) {
        const double v = m.elevation[j][i];
        e.elevation_low[j][i] = first ? v : std::min(e.elevation_low[j][i], v);
        e.elevation_high[j][i] = first ? v : std::max(e.elevation_high[j][i], v);
      }
    }
    first = false;
  }
  if (first) {  // no member succeeded: no envelope
    e.elevation_low.assign(probes, {});
    e.elevation_high.assign(probes, {});
    e.force_low.clear();
    e.force_high.clear();
  }
  // the ensemble's status: a cancellation, else the first member that diverged
  for (const EnsembleMember& m : e.member) {
    if (m.status == RunStatus::kCancelled) {
      out.status = RunStatus::kCancelled;
      out.reason = "cancelled";
      break;
    }
    if (m.status == RunStatus::kDiverged && out.status == RunStatus::kSucceeded) {
      out.status = RunStatus::kDiverged;
      out.reason = "ensemble member " + std::to_string(m.member) + ": " + m.reason;
    }
  }
  out.ensemble = std::move(e);
  // the verdict with the ensemble's own check
  if (out.status == RunStatus::kSucceeded) assess_quality(p, out);
  out.diagnostics.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace slosh::core
