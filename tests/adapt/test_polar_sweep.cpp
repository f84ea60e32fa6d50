// The sweep of a polar (polar_sweep.hpp): the --alpha ranges and their refusals, the chains'
// order (a cold start nearest zero, then outward, each from its neighbour), and the runs in this
// process and in worker processes with a fake angle run whose "solution" names its angle: every
// warm start gets its neighbour's solution, a failing angle makes its successor start cold, and
// a worker that dies fails the angles it had not reported.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <unistd.h>

#include "hymesh/error.hpp"
#include "hymesh/polar_sweep.hpp"

using namespace hymesh;

TEST(PolarSweep, AlphaRanges) {
  EXPECT_EQ(parse_alpha_range("-2:8:2"), (std::vector<double>{-2, 0, 2, 4, 6, 8}));
  EXPECT_EQ(parse_alpha_range("0:1:0.3"), (std::vector<double>{0, 0.3, 0.6, 0.9}));
  EXPECT_EQ(parse_alpha_range("0:0.3:0.1"), (std::vector<double>{0, 0.1, 0.2, 0.3}));
  EXPECT_EQ(parse_alpha_range("-0.2:0:0.1"), (std::vector<double>{-0.2, -0.1, 0}));
  EXPECT_EQ(parse_alpha_range("3:3:1"), (std::vector<double>{3}));
  for (const char* bad : {"8:-2:1", "0:8:0", "0:8:-1", "a:8:1", "0:8", "0:8:1:2", "nan:1:1", "0:inf:1", "0:1e9:0.001",
                          "", "0::1", " 0:1:1"})
    EXPECT_THROW(parse_alpha_range(bad), InputError) << bad;
}

TEST(PolarSweep, ChainsStartNearestZeroAndMarchOutward) {
  const std::vector<double> a = parse_alpha_range("-2:8:1");  // 11 angles, 0 at index 2
  const auto one = polar_chains(a, 1);
  ASSERT_EQ(one.size(), 1u);
  std::vector<std::size_t> order;
  for (const PolarStep& s : one[0]) order.push_back(s.angle);
  EXPECT_EQ(order, (std::vector<std::size_t>{2, 3, 4, 5, 6, 7, 8, 9, 10, 1, 0}));
  EXPECT_FALSE(one[0][0].from);
  EXPECT_EQ(*one[0][1].from, 2u);
  EXPECT_EQ(*one[0][9].from, 2u);   // -1 from 0
  EXPECT_EQ(*one[0][10].from, 1u);  // -2 from -1

  const auto two = polar_chains(a, 2);  // blocks -2..2 and 3..8
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0][0].angle, 2u);
  EXPECT_EQ(two[1][0].angle, 5u);  // 3 deg: the block's angle nearest zero
  std::set<std::size_t> seen;
  for (const auto& chain : two)
    for (const PolarStep& s : chain) {
      EXPECT_TRUE(seen.insert(s.angle).second);
      if (s.from) {
        EXPECT_EQ(std::max(s.angle, *s.from) - std::min(s.angle, *s.from), 1u);
      }
    }
  EXPECT_EQ(seen.size(), a.size());
  EXPECT_EQ(polar_chains(a, 40).size(), a.size());  // one angle per process at most
  EXPECT_THROW(polar_chains(a, 0), InputError);
  EXPECT_THROW(polar_chains(std::vector<double>{}, 1), InputError);
  EXPECT_THROW(polar_chains(std::vector<double>{1, 0}, 1), InputError);
}

namespace {

// A "solve" whose solution is one state naming its angle; it checks that its start is the
// solution of the angle it is said to start from.
PolarPoint fake_run(double alpha, std::optional<double> from, const std::vector<Conserved>& start,
                    std::vector<Conserved>& solution, double fail_at, double die_at) {
  if (alpha == die_at) _exit(9);
  if (alpha == fail_at) throw std::runtime_error("diverged on purpose");
  PolarPoint p;
  if (from.has_value() != !start.empty()) throw std::logic_error("start and its angle disagree");
  if (from && start[0][0] != 100.0 + *from) throw std::logic_error("the start is not the neighbour's solution");
  p.cl = 0.1 * alpha;
  p.iterations = from ? 5 : 50;
  p.converged = alpha != 7.0;  // one unconverged angle: listed, its solution still passed on
  solution = {Conserved{100.0 + alpha, 0.0, 0.0, 1.0}};
  return p;
}

std::vector<PolarPoint> sweep(int jobs, double fail_at, double die_at, std::size_t* calls = nullptr) {
  const std::vector<double> a = parse_alpha_range("-2:8:1");
  PolarSweepOptions o;
  o.jobs = jobs;
  std::size_t last_done = 0;
  o.on_point = [&](const PolarPoint&, std::size_t done, std::size_t total) {
    EXPECT_EQ(done, last_done + 1);
    EXPECT_EQ(total, a.size());
    last_done = done;
  };
  const auto run = [&](double alpha, std::optional<double> from, const std::vector<Conserved>& start,
                       std::vector<Conserved>& solution) {
    return fake_run(alpha, from, start, solution, fail_at, die_at);
  };
  auto points = run_polar_sweep(a, run, o);
  if (calls) *calls = last_done;
  return points;
}

}  // namespace

TEST(PolarSweep, InProcessWarmStartsFromTheNeighbour) {
  std::size_t calls = 0;
  const auto p = sweep(1, 99.0, 99.0, &calls);
  EXPECT_EQ(calls, 11u);
  for (const PolarPoint& q : p) {
    EXPECT_FALSE(q.failed) << q.alpha_deg << ": " << q.message;
    EXPECT_NEAR(q.cl, 0.1 * q.alpha_deg, 1e-15);
    EXPECT_EQ(q.warm_from.has_value(), q.alpha_deg != 0.0);
  }
  EXPECT_EQ(*p[0].warm_from, -1.0);
  EXPECT_EQ(*p[10].warm_from, 7.0);  // from the unconverged 7: its state is still a start
  EXPECT_FALSE(p[9].converged);
}

TEST(PolarSweep, AFailedAngleIsReportedAndItsSuccessorStartsCold) {
  const auto p = sweep(1, 4.0, 99.0);
  EXPECT_TRUE(p[6].failed);
  EXPECT_FALSE(p[6].converged);
  EXPECT_EQ(p[6].message, "diverged on purpose");
  EXPECT_FALSE(p[7].warm_from);  // 5 deg: cold
  EXPECT_EQ(p[7].iterations, 50);
  EXPECT_EQ(*p[8].warm_from, 5.0);
  EXPECT_FALSE(p[0].failed);
}

TEST(PolarSweep, WorkerProcessesGiveTheSameAngles) {
  const auto one = sweep(1, 4.0, 99.0);
  const auto three = sweep(3, 4.0, 99.0);
  ASSERT_EQ(three.size(), one.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(three[i].alpha_deg, one[i].alpha_deg);
    EXPECT_EQ(three[i].failed, one[i].failed);
    EXPECT_EQ(three[i].cl, one[i].cl);
  }
  // Blocks -2..0, 1..4, 5..8: cold starts at 0, 1 and 5.
  EXPECT_FALSE(three[2].warm_from);
  EXPECT_FALSE(three[3].warm_from);
  EXPECT_FALSE(three[7].warm_from);
  EXPECT_EQ(*three[4].warm_from, 1.0);
  EXPECT_EQ(*three[1].warm_from, 0.0);
}

TEST(PolarSweep, AWorkerThatDiesFailsItsRemainingAngles) {
  const auto p = sweep(2, 99.0, 5.0);  // blocks -2..2 and 3..8, the second dies at 5
  for (double a : {-2.0, -1.0, 0.0, 1.0, 2.0, 3.0, 4.0}) EXPECT_FALSE(p[static_cast<std::size_t>(a + 2)].failed) << a;
  for (double a : {5.0, 6.0, 7.0, 8.0}) {
    const PolarPoint& q = p[static_cast<std::size_t>(a + 2)];
    EXPECT_TRUE(q.failed) << a;
    EXPECT_EQ(q.alpha_deg, a);
    EXPECT_NE(q.message.find("exit status 9"), std::string::npos) << q.message;
  }
}

TEST(PolarSweep, PointsRoundTripThroughJson) {
  PolarPoint p;
  p.alpha_deg = -1.5;
  p.cl = 0.125;
  p.cd = 1e-5;
  p.cm = -0.01;
  p.iterations = 17;
  p.drop_orders = 10.2;
  p.converged = true;
  p.message = "converged: x";
  p.time_s = 2.5;
  p.folder = "alpha_-1.50";
  p.warm_from = -1.0;
  const PolarPoint q = polar_point_from_json(polar_point_json(p));
  EXPECT_EQ(q.alpha_deg, p.alpha_deg);
  EXPECT_EQ(q.cl, p.cl);
  EXPECT_EQ(q.cd, p.cd);
  EXPECT_EQ(q.cm, p.cm);
  EXPECT_EQ(q.iterations, p.iterations);
  EXPECT_EQ(q.drop_orders, p.drop_orders);
  EXPECT_EQ(q.converged, p.converged);
  EXPECT_EQ(q.message, p.message);
  EXPECT_EQ(q.folder, p.folder);
  EXPECT_EQ(q.warm_from, p.warm_from);
  p.warm_from.reset();
  EXPECT_FALSE(polar_point_from_json(polar_point_json(p)).warm_from);
}
