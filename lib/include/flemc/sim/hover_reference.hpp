#pragma once
// The simplest FlatReference: hold a position and heading (all derivatives zero).

#include "flemc/control/controller.hpp"

namespace flemc {

class HoverReference final : public FlatReference {
 public:
  HoverReference(const Vec3& position_W_m, double psi_rad, double duration_s)
      : duration_s_(duration_s) {
    outputs_.r_W = position_W_m;
    outputs_.psi = psi_rad;
  }
  FlatOutputs sample(double /*t_s*/) const override { return outputs_; }
  double duration_s() const override { return duration_s_; }

 private:
  FlatOutputs outputs_;
  double duration_s_;
};

}  // namespace flemc
