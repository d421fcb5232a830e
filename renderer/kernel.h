// The Implicit Light Field's kernel family δ_abc(x) = 1 / (x^a + b)^c (x >= 0), used over distances in
// position (preprocessing) and over angles between viewing directions (frames).
#pragma once

#include <cmath>

namespace oic {

struct Kernel {
  double a = 2.0, b = 1.0, c = 1.0;

  double operator()(double x) const { return 1.0 / std::pow(std::pow(x, a) + b, c); }
  // δ(x) / δ(0): 1 at 0, falling; the scale the renderer keeps weights in.
  double Relative(double x) const { return std::pow(b / (std::pow(x, a) + b), c); }
  bool valid() const {
    return std::isfinite(a) && std::isfinite(b) && std::isfinite(c) && a > 0 && b > 0 && c > 0;
  }
};

}  // namespace oic
