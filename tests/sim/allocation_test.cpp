// ClosedLoopSimulator::run allocates nothing when the log is reserved. Counted by replacing the
// global (non-aligned) operator new/delete family of this test program with malloc/free
// wrappers that count while a flag is set.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "flemc/control/fl_emc_controller.hpp"
#include "flemc/control/indi_controller.hpp"
#include "flemc/control/se3_controller.hpp"
#include "flemc/sim/closed_loop.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "sim/test_controller.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* countedAllocate(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return countedAllocate(size); }
void* operator new[](std::size_t size) { return countedAllocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedAllocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return operator new(size, std::nothrow);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace flemc {
namespace {

TEST(SimAllocation, CounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  auto* p = new std::vector<double>(100);
  g_counting = false;
  delete p;
  EXPECT_GE(g_allocations.load(), 2);  // the vector object and its buffer
}

TEST(SimAllocation, RunAllocatesNothingWithAReservedLog) {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();
  Scenario scenario;
  scenario.duration_s = 2.0;
  scenario.initial_error.position_W_m = Vec3(0.1, 0.0, -0.1);
  scenario.sensors.position.noise_sigma_m = 0.002;
  scenario.sensors.position.latency_s = 0.01;
  scenario.sensors.position.rate_hz = 100.0;  // the test controller differentiates positions
  scenario.sensors.attitude.noise_sigma_rad = 0.002;
  scenario.sensors.gyro.noise_sigma_rad_s = 0.005;
  scenario.sensors.accelerometer.noise_sigma_m_s2 = 0.05;
  scenario.wind.mean_W_m_s = Vec3(3.0, 0.0, 0.0);
  scenario.wind.turbulence.intensity_m_s = Vec3::Constant(0.5);
  scenario.wind.gusts.push_back({0.5, 0.5, Vec3(0.0, 2.0, 0.0)});
  scenario.torque_disturbance.torque_B_Nm = Vec3(0.001, 0.0, 0.0);
  scenario.mismatch.mass_scale = 1.1;
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.2, 2.0);
  testing::TestController controller(v);
  SimulationLog log;
  log.reserve(sim.logRowCount(reference));

  g_allocations = 0;
  g_counting = true;
  const SimulationResult result = sim.run(controller, reference, &log);
  g_counting = false;
  EXPECT_FALSE(result.metrics.diverged);
  EXPECT_EQ(log.rows.size(), 1000u);
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(SimAllocation, FlEmcAndSe3UpdatesAllocateNothing) {
  // The controllers' per-step update() (predictors, normal form, flat map, mixer) on every
  // measurement set, through a run with noise, latency, wind and mismatch.
  Vehicle v;
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();
  Scenario scenario;
  scenario.duration_s = 1.0;
  scenario.sensors.position.noise_sigma_m = 0.002;
  scenario.sensors.position.latency_s = 0.01;
  scenario.sensors.position.rate_hz = 100.0;  // the test controller differentiates positions
  scenario.sensors.gyro.noise_sigma_rad_s = 0.005;
  scenario.sensors.accelerometer.noise_sigma_m_s2 = 0.05;
  scenario.wind.mean_W_m_s = Vec3(3.0, 0.0, 0.0);
  scenario.mismatch.mass_scale = 1.1;
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.2, 1.0);
  for (PositionMeasurementSet set :
       {PositionMeasurementSet::kPosition, PositionMeasurementSet::kPositionAcceleration,
        PositionMeasurementSet::kPositionAccelerationJerk}) {
    FlEmcOptions options;
    options.position_measurements = set;
    options.disturbance_order = set == PositionMeasurementSet::kPosition ? 1 : 2;
    options.horizontal.predictor.bandwidth_hz = options.vertical.predictor.bandwidth_hz = 2.0;
    FlEmcController controller(options, v, scenario.controller_rate_hz);
    g_allocations = 0;
    g_counting = true;
    const SimulationResult result = sim.run(controller, reference);
    g_counting = false;
    EXPECT_FALSE(result.metrics.diverged) << enumName(set);
    EXPECT_EQ(g_allocations.load(), 0) << enumName(set);
  }
  Se3Controller se3(Se3Options{}, v, scenario.controller_rate_hz);
  g_allocations = 0;
  g_counting = true;
  const SimulationResult result = sim.run(se3, reference);
  g_counting = false;
  EXPECT_FALSE(result.metrics.diverged);
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(SimAllocation, IndiUpdateAllocatesNothing) {
  // Filters, rotor model, estimator, flat map, mixer: a run with noise, latency, wind, drag and
  // mismatch, with both rotor models.
  Vehicle v;
  v.rotor_drag_per_s = Vec3(0.3, 0.3, 0.1).asDiagonal();
  Scenario scenario;
  scenario.duration_s = 1.0;
  scenario.sensors.position.noise_sigma_m = 0.002;
  scenario.sensors.position.latency_s = 0.01;
  scenario.sensors.gyro.noise_sigma_rad_s = 0.005;
  scenario.sensors.accelerometer.noise_sigma_m_s2 = 0.05;
  scenario.wind.mean_W_m_s = Vec3(3.0, 0.0, 0.0);
  scenario.mismatch.mass_scale = 1.1;
  ClosedLoopSimulator sim(v, scenario);
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.2, 1.0);
  for (RotorLagModel lag : {RotorLagModel::kLinear, RotorLagModel::kAsymmetric}) {
    IndiOptions options;
    options.rotor_model = lag;
    IndiController indi(options, v, scenario.controller_rate_hz);
    g_allocations = 0;
    g_counting = true;
    const SimulationResult result = sim.run(indi, reference);
    g_counting = false;
    EXPECT_FALSE(result.metrics.diverged) << enumName(lag);
    EXPECT_EQ(g_allocations.load(), 0) << enumName(lag);
  }
}

}  // namespace
}  // namespace flemc
