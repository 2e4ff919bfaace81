// flemc.FlatMap: flat outputs (r, psi and derivatives) -> attitude, body rates, thrust, inputs
// and torques, vectorised over samples.
#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "bindings.hpp"
#include "flemc/model/flat_map.hpp"

namespace flemc::python {
namespace {

/// The output columns of FlatMap.evaluate (trajectory.csv's names where they exist).
constexpr std::array<const char*, 17> kFlatMapColumns{
    "roll", "pitch", "yaw", "wx",    "wy",    "wz",    "zeta",  "chi",     "u1_ddot",
    "ux",   "uy",    "uz",  "thrust", "tau_x", "tau_y", "tau_z", "cos_tilt"};

/// Samples of a (n, 3) argument (or one (3,) sample), or none when it is absent.
struct Vec3Samples {
  const double* data = nullptr;
  py::ssize_t n = 0;
  Vec3 at(py::ssize_t i) const {
    if (data == nullptr) return Vec3::Zero();
    const double* p = data + 3 * (n == 1 ? 0 : i);
    return {p[0], p[1], p[2]};
  }
};

Vec3Samples vec3Samples(const std::optional<DoubleArray>& a, const char* name) {
  if (!a) return {};
  const bool one = a->ndim() == 1 && a->shape(0) == 3;
  if (!one && !(a->ndim() == 2 && a->shape(1) == 3)) {
    throw std::invalid_argument(std::string(name) + ": expected shape (n, 3) or (3,)");
  }
  return {a->data(), one ? 1 : a->shape(0)};
}

struct ScalarSamples {
  const double* data = nullptr;
  py::ssize_t n = 0;
  double at(py::ssize_t i) const { return data == nullptr ? 0.0 : data[n == 1 ? 0 : i]; }
};

ScalarSamples scalarSamples(const std::optional<DoubleArray>& a, const char* name) {
  if (!a) return {};
  if (a->ndim() > 1) throw std::invalid_argument(std::string(name) + ": expected shape (n,) or a number");
  return {a->data(), a->size()};
}

py::dict evaluate(const FlatMap& map, const DoubleArray& r, const std::optional<DoubleArray>& v,
                  const std::optional<DoubleArray>& a, const std::optional<DoubleArray>& jerk,
                  const std::optional<DoubleArray>& snap, const std::optional<DoubleArray>& psi,
                  const std::optional<DoubleArray>& psi_rate,
                  const std::optional<DoubleArray>& psi_acc) {
  const std::array<Vec3Samples, 5> vectors{vec3Samples(r, "r_W"), vec3Samples(v, "v_W"),
                                           vec3Samples(a, "a_W"), vec3Samples(jerk, "jerk_W"),
                                           vec3Samples(snap, "snap_W")};
  const std::array<ScalarSamples, 3> scalars{scalarSamples(psi, "psi"),
                                             scalarSamples(psi_rate, "psi_rate"),
                                             scalarSamples(psi_acc, "psi_acc")};
  py::ssize_t n = 1;
  for (const auto& s : vectors) n = std::max(n, s.n);
  for (const auto& s : scalars) n = std::max(n, s.n);
  for (const auto& s : vectors) {
    if (s.n > 1 && s.n != n) throw std::invalid_argument("flat outputs of different lengths");
  }
  for (const auto& s : scalars) {
    if (s.n > 1 && s.n != n) throw std::invalid_argument("flat outputs of different lengths");
  }
  constexpr auto kColumns = static_cast<py::ssize_t>(kFlatMapColumns.size());
  py::array_t<double> block({kColumns, n});
  py::array_t<bool> inside(n);
  py::array_t<int> status(n);
  double* out = block.mutable_data();
  bool* in = inside.mutable_data();
  int* st = status.mutable_data();
  withoutGil([&] {
    for (py::ssize_t i = 0; i < n; ++i) {
      FlatOutputs y;
      y.r_W = vectors[0].at(i);
      y.v_W = vectors[1].at(i);
      y.a_W = vectors[2].at(i);
      y.jerk_W = vectors[3].at(i);
      y.snap_W = vectors[4].at(i);
      y.psi = scalars[0].at(i);
      y.psi_rate = scalars[1].at(i);
      y.psi_acc = scalars[2].at(i);
      const FlatMapResult f = map.evaluate(y);
      const double row[kColumns] = {
          f.x.euler_xyz[0], f.x.euler_xyz[1], f.x.euler_xyz[2], f.x.w_B[0],     f.x.w_B[1],
          f.x.w_B[2],       f.x.zeta,         f.x.chi,          f.u_bar.u1_ddot, f.u_bar.u_B[0],
          f.u_bar.u_B[1],   f.u_bar.u_B[2],   f.thrust_N,       f.torque_B_Nm[0], f.torque_B_Nm[1],
          f.torque_B_Nm[2], f.cos_tilt};
      for (py::ssize_t c = 0; c < kColumns; ++c) out[c * n + i] = row[c];
      in[i] = f.status == DomainStatus::kInside;
      st[i] = static_cast<int>(f.status);
    }
  });
  py::dict columns;
  for (py::ssize_t c = 0; c < kColumns; ++c) {
    columns[kFlatMapColumns[static_cast<std::size_t>(c)]] =
        columnView(out + c * n, static_cast<std::size_t>(n), 1, block);
  }
  columns["inside"] = inside;
  columns["status"] = status;
  return columns;
}

}  // namespace

void bindFlatMap(py::module_& m) {
  py::list names;
  for (const DomainStatus s : {DomainStatus::kInside, DomainStatus::kNonFinite,
                               DomainStatus::kThrustTooSmall, DomainStatus::kRollSingular,
                               DomainStatus::kPitchSingular}) {
    names.append(describe(s));
  }
  m.attr("domain_status_names") = py::tuple(names);

  py::class_<FlatMap>(m, "FlatMap",
                      "The flat map of a vehicle: flat outputs (position r_W and heading psi "
                      "with their derivatives) -> attitude, body rates, collective thrust, "
                      "extended input and body torques.")
      .def(py::init([](const Vehicle& v) { return FlatMap(v.mass_kg, v.inertia_kgm2); }),
           py::arg("vehicle"),
           "FlatMap(vehicle): the map for a flemc.Vehicle (its mass [kg] and inertia "
           "[kg m^2]), e.g. config.vehicle.")
      .def("evaluate", &evaluate, py::arg("r_W"), py::arg("v_W") = py::none(),
           py::arg("a_W") = py::none(), py::arg("jerk_W") = py::none(),
           py::arg("snap_W") = py::none(), py::arg("psi") = py::none(),
           py::arg("psi_rate") = py::none(), py::arg("psi_acc") = py::none(),
           "evaluate(r_W, v_W=None, a_W=None, jerk_W=None, snap_W=None, psi=None, "
           "psi_rate=None, psi_acc=None) -> dict of ndarray\n\n"
           "The map at n samples: r_W [m], v_W [m/s], a_W [m/s^2], jerk_W [m/s^3], snap_W "
           "[m/s^4] of shape (n, 3) (or (3,) for one sample, repeated); psi [rad], psi_rate "
           "[rad/s], psi_acc [rad/s^2] of shape (n,) or numbers. None is zero. World frame z "
           "up, gravity -9.81 m/s^2 along z.\n\n"
           "Returns arrays of shape (n,): roll, pitch, yaw [rad] (R_WB = Rx Ry Rz), wx, wy, wz "
           "body rates [rad/s], zeta = thrust / mass [m/s^2], chi = d zeta/dt [m/s^3], u1_ddot "
           "[m/s^4], ux, uy, uz = J^-1 tau [rad/s^2], thrust [N], tau_x, tau_y, tau_z [N m], "
           "cos_tilt, inside (bool: the sample lies in the FL domain) and status (int, an "
           "index into flemc.domain_status_names). Outside the domain the values are finite "
           "placeholders: check inside.")
      .def_property_readonly("mass_kg", &FlatMap::mass, "Mass [kg].");
}

}  // namespace flemc::python
