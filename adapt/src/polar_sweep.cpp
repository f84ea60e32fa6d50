#include "hymesh/polar_sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <map>
#include <omp.h>
#include <poll.h>
#include <set>
#include <sys/wait.h>
#include <unistd.h>

#include "hymesh/error.hpp"

namespace hymesh {

namespace {

double parse_number(const std::string& text, const std::string& spec, const char* what) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v))
    throw InputError("--alpha", fmt::format("'{}': {} '{}' is not a finite number (the form is A0:A1:STEP, "
                                            "in degrees)", spec, what, text));
  return v;
}

}  // namespace

std::vector<double> parse_alpha_range(const std::string& spec) {
  const std::size_t c1 = spec.find(':');
  const std::size_t c2 = c1 == std::string::npos ? std::string::npos : spec.find(':', c1 + 1);
  if (c2 == std::string::npos || spec.find(':', c2 + 1) != std::string::npos)
    throw InputError("--alpha", fmt::format("'{}' is not of the form A0:A1:STEP (degrees, e.g. -2:8:1)", spec));
  const double a0 = parse_number(spec.substr(0, c1), spec, "A0");
  const double a1 = parse_number(spec.substr(c1 + 1, c2 - c1 - 1), spec, "A1");
  const double step = parse_number(spec.substr(c2 + 1), spec, "STEP");
  if (a0 > a1) throw InputError("--alpha", fmt::format("'{}': A0 = {} is above A1 = {}", spec, a0, a1));
  if (step <= 0.0) throw InputError("--alpha", fmt::format("'{}': STEP = {} is not positive", spec, step));
  const double steps = std::floor((a1 - a0) / step + 1e-9);
  if (steps >= 10000.0)
    throw InputError("--alpha", fmt::format("'{}' makes {} angles; at most 10000", spec, steps + 1));
  std::vector<double> alphas;
  for (int i = 0; i <= static_cast<int>(steps); ++i) {
    // Rounded to 1e-9 degrees, so that -2 + 20 * 0.1 is 0 and names its folder alike.
    const double a = std::round((a0 + i * step) * 1e9) / 1e9;
    alphas.push_back(a == 0.0 ? 0.0 : a);
  }
  return alphas;
}

std::vector<PolarChain> polar_chains(std::span<const double> alphas, int jobs) {
  if (alphas.empty()) throw InputError("polar", "no angles of attack");
  if (jobs < 1) throw InputError("-j", fmt::format("{} processes: at least 1", jobs));
  for (std::size_t i = 1; i < alphas.size(); ++i)
    if (!(alphas[i] > alphas[i - 1])) throw InputError("polar", "the angles of attack are not ascending");
  const std::size_t n = alphas.size();
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(jobs), n);
  std::vector<PolarChain> chains;
  for (std::size_t c = 0; c < k; ++c) {
    const std::size_t lo = c * n / k, hi = (c + 1) * n / k;
    std::size_t s = lo;
    for (std::size_t i = lo; i < hi; ++i)
      if (std::abs(alphas[i]) < std::abs(alphas[s])) s = i;
    PolarChain chain{{s, std::nullopt}};
    for (std::size_t i = s + 1; i < hi; ++i) chain.push_back({i, i - 1});
    for (std::size_t i = s; i-- > lo;) chain.push_back({i, i + 1});
    chains.push_back(std::move(chain));
  }
  return chains;
}

nlohmann::json polar_point_json(const PolarPoint& p) {
  nlohmann::json j = {{"alpha_deg", p.alpha_deg},
                      {"cl", p.cl},
                      {"cd", p.cd},
                      {"cm", p.cm},
                      {"iterations", p.iterations},
                      {"residual_drop_orders", p.drop_orders},
                      {"converged", p.converged},
                      {"failed", p.failed},
                      {"message", p.message},
                      {"time_s", p.time_s},
                      {"folder", p.folder}};
  j["warm_from_alpha_deg"] = p.warm_from ? nlohmann::json(*p.warm_from) : nlohmann::json(nullptr);
  return j;
}

PolarPoint polar_point_from_json(const nlohmann::json& j) {
  PolarPoint p;
  p.alpha_deg = j.at("alpha_deg").get<double>();
  p.cl = j.at("cl").get<double>();
  p.cd = j.at("cd").get<double>();
  p.cm = j.at("cm").get<double>();
  p.iterations = j.at("iterations").get<int>();
  p.drop_orders = j.at("residual_drop_orders").get<double>();
  p.converged = j.at("converged").get<bool>();
  p.failed = j.at("failed").get<bool>();
  p.message = j.at("message").get<std::string>();
  p.time_s = j.at("time_s").get<double>();
  p.folder = j.at("folder").get<std::string>();
  if (!j.at("warm_from_alpha_deg").is_null()) p.warm_from = j.at("warm_from_alpha_deg").get<double>();
  return p;
}

namespace {

// Runs a chain's steps in order; `emit(angle index, point)` after each.
void run_chain(const PolarChain& chain, std::span<const double> alphas, const PolarAngleRun& run,
               const std::function<void(std::size_t, const PolarPoint&)>& emit) {
  std::map<std::size_t, std::vector<Conserved>> solved;
  for (const PolarStep& step : chain) {
    static const std::vector<Conserved> cold;
    const std::vector<Conserved>* start = &cold;
    std::optional<double> from;
    if (step.from)
      if (auto it = solved.find(*step.from); it != solved.end()) {
        start = &it->second;
        from = alphas[*step.from];
      }
    std::vector<Conserved> solution;
    PolarPoint p;
    try {
      p = run(alphas[step.angle], from, *start, solution);
    } catch (const std::exception& e) {
      p = PolarPoint{};
      p.failed = true;
      p.message = e.what();
    }
    p.alpha_deg = alphas[step.angle];
    p.warm_from = from;
    if (p.failed) p.converged = false;
    if (!p.failed && !solution.empty()) solved[step.angle] = std::move(solution);
    emit(step.angle, p);
  }
}

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) _exit(4);  // the parent is gone: nobody to report to
    done += static_cast<std::size_t>(n);
  }
}

struct Worker {
  pid_t pid = -1;
  int fd = -1;
  std::string buffer;
  std::set<std::size_t> pending;  // angles not yet reported
};

std::string exit_text(int status) {
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {}", WTERMSIG(status));
  return fmt::format("exit status {}", WEXITSTATUS(status));
}

Worker start_worker(const PolarChain& chain, std::span<const double> alphas, const PolarAngleRun& run,
                    const std::vector<Worker>& started) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("polar: cannot make a pipe for a worker process");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("polar: cannot fork a worker process");
  if (pid == 0) {
    ::close(fds[0]);
    for (const Worker& w : started) ::close(w.fd);
    omp_set_num_threads(1);
    try {
      run_chain(chain, alphas, run, [&](std::size_t angle, const PolarPoint& p) {
        write_all(fds[1], nlohmann::json{{"angle", angle}, {"point", polar_point_json(p)}}.dump() + "\n");
      });
    } catch (...) {
      _exit(5);
    }
    ::close(fds[1]);
    // No exit handlers: they belong to the parent (its files, its PETSc if any).
    _exit(0);
  }
  ::close(fds[1]);
  Worker w{pid, fds[0], {}, {}};
  for (const PolarStep& s : chain) w.pending.insert(s.angle);
  return w;
}

// Reads what a worker has sent; false at its end (the pipe closed).
bool read_worker(Worker& w, const std::function<void(std::size_t, const PolarPoint&)>& emit) {
  char chunk[4096];
  const ssize_t n = ::read(w.fd, chunk, sizeof chunk);
  if (n < 0 && errno == EINTR) return true;
  if (n <= 0) return false;
  w.buffer.append(chunk, static_cast<std::size_t>(n));
  for (std::size_t nl; (nl = w.buffer.find('\n')) != std::string::npos;) {
    const nlohmann::json j = nlohmann::json::parse(w.buffer.substr(0, nl));
    w.buffer.erase(0, nl + 1);
    const auto angle = j.at("angle").get<std::size_t>();
    w.pending.erase(angle);
    emit(angle, polar_point_from_json(j.at("point")));
  }
  return true;
}

void run_in_processes(const std::vector<PolarChain>& chains, std::span<const double> alphas,
                      const PolarAngleRun& run, const std::function<void(std::size_t, const PolarPoint&)>& emit) {
  std::vector<Worker> workers;
  for (const PolarChain& chain : chains) workers.push_back(start_worker(chain, alphas, run, workers));
  std::size_t open = workers.size();
  while (open > 0) {
    std::vector<pollfd> fds;
    std::vector<Worker*> polled;
    for (Worker& w : workers)
      if (w.fd >= 0) {
        fds.push_back({w.fd, POLLIN, 0});
        polled.push_back(&w);
      }
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("polar: poll on the worker processes failed");
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].revents == 0) continue;
      Worker& w = *polled[i];
      if (read_worker(w, emit)) continue;
      ::close(w.fd);
      w.fd = -1;
      --open;
      int status = 0;
      ::waitpid(w.pid, &status, 0);
      for (std::size_t angle : w.pending) {
        PolarPoint p;
        p.alpha_deg = alphas[angle];
        p.failed = true;
        p.message = fmt::format("its worker process ended before this angle ({})", exit_text(status));
        emit(angle, p);
      }
      w.pending.clear();
    }
  }
}

}  // namespace

std::vector<PolarPoint> run_polar_sweep(std::span<const double> alphas, const PolarAngleRun& run,
                                        const PolarSweepOptions& options) {
  const std::vector<PolarChain> chains = polar_chains(alphas, options.jobs);
  std::vector<PolarPoint> points(alphas.size());
  std::size_t done = 0;
  const auto emit = [&](std::size_t angle, const PolarPoint& p) {
    points[angle] = p;
    ++done;
    if (options.on_point) options.on_point(p, done, alphas.size());
  };
  if (chains.size() == 1) {
    run_chain(chains.front(), alphas, run, emit);
  } else {
    run_in_processes(chains, alphas, run, emit);
  }
  return points;
}

}  // namespace hymesh
