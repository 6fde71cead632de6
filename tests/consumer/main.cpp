#include <iostream>
#include <pathdeform/deformer.hpp>

int main() {
  using namespace pathdeform;
  const Unicycle model;
  Deformer deformer(model, {Body(0, {{-0.4, -0.3}, {0.4, -0.3}, {0.4, 0.3}, {-0.4, 0.3}})}, {});
  Path path = integrateInputs(model, Vec::Zero(3), {{Vec2(1.0, 0.0), 6.0}}, 0.04);
  const DeformationResult r = deformer.deform(path, ObstaclePoints({Vec2(3.0, 0.1)}));
  std::cout << to_string(r.status) << " after " << r.iterations << " iterations\n";
  return r.status == Status::CollisionFree ? 0 : 1;
}
