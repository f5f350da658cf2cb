// The step loop allocates nothing (STYLE 6): count every operator new while stepping.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "pgaccs/sim/batch_simulator.h"
#include "pgaccs/sim/simulator.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace pgaccs;

// The NEDC, behind a lead that enters at 50 m (or on a free road).
Scenario nedc_run(bool with_lead) {
  Scenario s;
  s.cycle = nedc();
  s.controller.set_speed_mps = 200.0 / 3.6;
  if (with_lead) {
    OtherVehicle lead;
    lead.entry_gap_m = 50.0;
    lead.speed = SpeedProfile({0.0, 100.0}, {5.0, 10.0});
    s.traffic.push_back(lead);
  }
  return s;
}

TEST(StepLoop, AllocatesNothing) {
  Simulator sim(nedc_run(true));
  const long before = g_allocations.load();
  long steps = 0;
  while (!sim.done()) {
    (void)sim.step();
    ++steps;
  }
  EXPECT_EQ(g_allocations.load() - before, 0) << "over " << steps << " steps";
  EXPECT_GT(steps, 100000);
}

// The row-less step (runs without a trace), on a free road and behind traffic.
TEST(StepLoop, RowLessStepAllocatesNothing) {
  for (const bool traffic : {false, true}) {
    Simulator sim(nedc_run(traffic));
    const long before = g_allocations.load();
    while (!sim.done()) sim.advance();
    EXPECT_EQ(g_allocations.load() - before, 0) << (traffic ? "with traffic" : "free road");
  }
}

// The batch engine allocates its lanes once per run, however long the run: a batch of free-road
// cruising cars (every instruction set steps them) run for 100 s and for 1,000 s allocates the
// same.
long batch_run_allocations(double stop_time_s) {
  std::vector<Scenario> cars;
  for (int k = 0; k < 11; ++k) {
    Scenario s;
    s.controller.cruise = k % 3 == 0 ? CruiseMode::ConstantSpeed : CruiseMode::PulseAndGlide;
    s.controller.set_speed_mps = (50.0 + 5.0 * k) / 3.6;
    s.initial_speed_mps = s.controller.set_speed_mps;
    s.stop.time_s = stop_time_s;
    cars.push_back(s);
  }
  BatchSimulator batch(cars);
  const long before = g_allocations.load();
  batch.run();
  EXPECT_EQ(batch.lane_cars(), cars.size());
  return g_allocations.load() - before;
}

TEST(StepLoop, BatchEngineAllocatesNothingPerStep) {
  EXPECT_EQ(batch_run_allocations(100.0), batch_run_allocations(1000.0));
}
