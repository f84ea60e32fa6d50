#pragma once
// A CFL ceiling for the implicit scheme once the limiter is frozen (or off): the iteration is then
// a defect correction whose rate the first-order Jacobian sets, and the CFL number that rate is
// best at differs by case and over a run. The solver keeps two: one before the end game (floor
// cfl, top cfl_max) and one in it (floor cfl_max, top cfl_max_end_game; steady_solver.hpp).
//
// The ceiling starts at `top` and is halved, down to `floor`, when the residual reaches no new
// minimum in `stall_iterations`: the defect correction does not support it. A halving answers a
// transient, though (the 524k-cell M 0.8 O-grid, halved from 3000 to 300 by the ripples right
// after its freeze, then fell 0.002 orders per iteration at 300 for 1600 iterations), while on
// other meshes the lower ceiling is the faster one for good (the 8k-cell O-grid falls 0.12
// orders per iteration at 375 and 0.02 at 750). So the ceiling is probed, not simply raised:
// where the drop over a window of kWindow iterations at a halved ceiling is slower than
// kSlowRate, it is doubled for one window, kept if the drop got faster and restored if not,
// the next probe then kBackoff windows later. Measured (solver/README.md, session 7): it found no
// better ceiling on that N 512 grid (three probes to 600, all undone) and none for the drag
// studies' big transferred solves (CFL 10 worse than 5 there: their limiter was frozen too
// early); it gave the main job's cycle 2 6.1 orders in its 400 iterations instead of 5.4.
//
// At the floor the ceiling has nothing left to try. A residual whose best falls less than
// kFloorRate per iteration over kFloorWindow iterations there is reported (creeping_at_floor):
// the frozen solve of the sharp NACA 0012 loop's 85k-cell cycle 3 crept 0.0185 -> 0.0146 in 2500
// iterations at CFL 5 (its limiter frozen 80 iterations into a transferred start), while the
// same state with the limiter recomputed converged in 477. The solver then refreshes the limiter.
namespace hymesh {

class CflCeiling {
 public:
  static constexpr int kWindow = 50;
  static constexpr int kBackoff = 4;
  static constexpr double kSlowRate = 0.01;  // orders of residual drop per iteration
  static constexpr int kFloorWindow = 100;
  static constexpr double kFloorRate = 0.002;  // orders per iteration

  // Requires floor <= top and stall_iterations >= 1.
  CflCeiling(double floor, double top, int stall_iterations);

  // Start (or restart, after a limiter refresh) at the top, counting from residual `res`.
  void reset(double res);

  // One iteration with residual `res` at CFL number `cfl`; returns the new ceiling.
  double update(double res, double cfl);

  double ceiling() const { return cap_; }
  bool probing() const { return probing_; }
  // True right after an update that completed kFloorWindow iterations at the floor with the best
  // residual falling less than kFloorRate per iteration (never when floor == top: a fixed CFL
  // number that converges slowly is no stall).
  bool creeping_at_floor() const { return creeping_; }
  int stall_iterations() const { return stall_iterations_; }

 private:
  void step_ceiling(double res, double cfl);
  void watch_floor();
  void start_window();
  void fail_probe();

  double floor_, top_, cap_;
  int stall_iterations_;
  double best_ = 0.0, window_best_ = 0.0;
  int stall_ = 0, window_its_ = 0, wait_ = 0;
  bool probing_ = false;
  int floor_its_ = 0;
  double floor_best_ = 0.0;
  bool creeping_ = false;
  double rate_before_ = 0.0, cap_before_ = 0.0;
};

}  // namespace hymesh
