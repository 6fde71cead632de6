// Every model's Jacobians against finite differences, and the structure of the trailer's
// extended fields (spec §9, §10, §14 "Model checks").

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "pathdeform/models.hpp"
#include "test_support.hpp"

namespace pathdeform {
namespace {

using test::numericJacobian;
using test::randomVector;

// Two trailers behind a unicycle (q = x, y, theta, phi1, phi2), written only as fields: the
// finite-difference model must handle any such system. Extra fields: the transposed rolling
// constraints would do; here any completion that keeps B invertible is enough.
std::shared_ptr<KinematicModel> twoTrailers() {
  const double l1 = 0.8, l2 = 0.7;
  auto fields = [=](const Vec& q) {
    const double th = q[2], t1 = q[2] + q[3], t2 = q[2] + q[3] + q[4];
    Mat B = Mat::Zero(5, 5);
    // Speed: robot moves, trailer 1 heading rate sin(theta - t1)/l1, trailer 2 follows.
    const double v1 = std::cos(th - t1);
    const double w1 = std::sin(th - t1) / l1;
    const double w2 = v1 * std::sin(t1 - t2) / l2;
    B.col(0) << std::cos(th), std::sin(th), 0, w1, w2 - w1;
    B.col(1) << 0, 0, 1, -1, 0;
    B.col(2) << -std::sin(th), std::cos(th), 0, 0, 0;
    B.col(3) << 0, 0, 0, 1, 0;
    B.col(4) << 0, 0, 0, 0, 1;
    return B;
  };
  return std::make_shared<FieldModel>("two_trailers", 5, 2, fields,
                                      std::vector<FieldModel::Frame>{}, std::vector<int>{2, 3, 4});
}

std::vector<std::shared_ptr<KinematicModel>> allModels() {
  std::vector<std::shared_ptr<KinematicModel>> models{
      std::make_shared<Unicycle>(),        std::make_shared<Trailer>(0.65, 0.90),
      std::make_shared<Trailer>(0.5, 1.0), std::make_shared<Car>(0.3302, 0.4189),
      std::make_shared<Car>(2.79, 0.70),   twoTrailers(),
      // Trailers behind a unicycle or a car, off-axle, one hitch ahead of its axle.
      std::make_shared<Articulated>(Articulated::Tractor::Unicycle,
                                    std::vector<Articulated::Link>{{0.3, 0.8}, {-0.2, 0.7}}),
      std::make_shared<Articulated>(Articulated::Tractor::Car,
                                    std::vector<Articulated::Link>{{0.0, 8.1}}, 3.6, 0.55)};
  // Every model of the registry, with its defaults: a new model joins the battery.
  for (const ModelDescription& d : builtInModels()) {
    std::vector<double> values;
    for (const ModelParameter& p : d.parameters) values.push_back(p.default_value);
    models.push_back(d.make(values));
  }
  return models;
}

Vec randomConfiguration(std::mt19937& rng, const KinematicModel& m) {
  Vec q = randomVector(rng, m.n(), -3.0, 3.0);
  for (int i = 3; i < m.n(); ++i) q[i] = randomVector(rng, 1, -1.2, 1.2)[0];  // trailer/steering
  return q;
}

// The generic battery: adding a model means adding it to allModels().
TEST(ModelBattery, FieldJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(test::seed());
  const double h = 1e-6, tol = 2e-7;  // central differences: error O(h^2) + round-off/h
  for (const auto& model : allModels()) {
    const int n = model->n();
    for (int trial = 0; trial < 50; ++trial) {
      const Vec q = randomConfiguration(rng, *model);
      const Vec u = randomVector(rng, n, -2.0, 2.0);
      Mat A(n, n), dX(n, n), sum = Mat::Zero(n, n);
      model->contractedJacobian(q, u, A);
      const Mat A_fd = numericJacobian(
          [&](const Vec& x) {
            Mat B(n, n);
            model->fields(x, B);
            return Vec(B * u);
          },
          q, h);
      EXPECT_LT((A - A_fd).cwiseAbs().maxCoeff(), tol * (1 + A_fd.cwiseAbs().maxCoeff()))
          << model->name() << " seed " << test::seed();
      for (int i = 0; i < n; ++i) {
        model->fieldJacobian(i, q, dX);
        const Mat dX_fd = numericJacobian(
            [&](const Vec& x) {
              Mat B(n, n);
              model->fields(x, B);
              return Vec(B.col(i));
            },
            q, h);
        EXPECT_LT((dX - dX_fd).cwiseAbs().maxCoeff(), tol * (1 + dX_fd.cwiseAbs().maxCoeff()))
            << model->name() << " field " << i;
        sum += u[i] * dX;
      }
      // Built-in models agree to round-off; finite-difference models to their own FD error.
      EXPECT_LT((sum - A).cwiseAbs().maxCoeff(), 1e-8 * (1 + A.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(ModelBattery, FrameJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(test::seed() + 1);
  for (const auto& model : allModels()) {
    const int n = model->n();
    for (int f = 0; f < model->frameCount(); ++f) {
      for (int trial = 0; trial < 30; ++trial) {
        const Vec q = randomConfiguration(rng, *model);
        Mat3X J(3, n);
        model->framePose(f, q, J);
        const Mat J_fd = numericJacobian(
            [&](const Vec& x) {
              Mat3X scratch(3, n);
              const Pose2 X = model->framePose(f, x, scratch);
              return Vec(Eigen::Vector3d(X.origin.x(), X.origin.y(), X.heading));
            },
            q, 1e-6);
        EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-7) << model->name() << " frame " << f;
      }
    }
  }
}

TEST(ModelBattery, ExtendedFieldsAreInvertibleAlongRandomPaths) {
  std::mt19937 rng(test::seed() + 2);
  for (const auto& model : allModels()) {
    const int n = model->n();
    Vec q = randomConfiguration(rng, *model);
    Mat B(n, n);
    for (int step = 0; step < 200; ++step) {
      q += randomVector(rng, n, -0.05, 0.05);
      model->fields(q, B);
      const Eigen::JacobiSVD<Mat> svd(B);
      EXPECT_GT(svd.singularValues().minCoeff(), 1e-3) << model->name();
    }
  }
}

TEST(Trailer, DeterminantMatchesClosedForm) {
  std::mt19937 rng(test::seed() + 3);
  const Trailer m(0.5, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec q = randomVector(rng, 4, -3.0, 3.0);
    Mat B(4, 4);
    m.fields(q, B);
    const double lr = 0.5, lt = 1.0, cp = std::cos(q[3]), sp = std::sin(q[3]);
    const double closed = (lt * lt + (lt + lr * cp) * (lt + lr * cp) + sp * sp) / lt;  // spec §9.2
    EXPECT_NEAR(std::abs(B.determinant()), closed, 1e-12);
  }
}

// X_3 and X_4 are the rolling constraints: Euclidean-orthogonal to X_1, X_2 (spec §9.1), and
// along X_1, X_2 the trailer axle has no lateral velocity (checked by finite differences).
RC_GTEST_PROP(Trailer, ExtraFieldsAreTheRollingConstraints, ()) {
  const double lr = 0.65, lt = 0.90;
  const Trailer m(lr, lt);
  const auto angle = [] { return *rc::gen::inRange(-3141, 3141) / 1000.0; };
  Vec q(4);
  q << *rc::gen::inRange(-100, 100) / 10.0, *rc::gen::inRange(-100, 100) / 10.0, angle(),
      angle() / 2.5;
  Mat B(4, 4);
  m.fields(q, B);
  for (int a = 2; a < 4; ++a)
    for (int b = 0; b < 2; ++b) RC_ASSERT(std::abs(B.col(a).dot(B.col(b))) < 1e-12);
  auto axle = [&](const Vec& x) {
    const Vec2 H(x[0] - lr * std::cos(x[2]), x[1] - lr * std::sin(x[2]));
    return Vec2(H - lt * Vec2(std::cos(x[2] + x[3]), std::sin(x[2] + x[3])));
  };
  const Vec2 lateral(-std::sin(q[2] + q[3]), std::cos(q[2] + q[3]));
  for (int i = 0; i < 2; ++i) {
    const double e = 1e-6;
    const Vec2 v = (axle(q + e * B.col(i)) - axle(q - e * B.col(i))) / (2 * e);
    RC_ASSERT(std::abs(v.dot(lateral)) < 1e-8);
  }
  // The robot's own wheels: no lateral velocity along X_1, X_2 either.
  const Vec2 robot_lateral(-std::sin(q[2]), std::cos(q[2]));
  for (int i = 0; i < 2; ++i) RC_ASSERT(std::abs(B.col(i).head<2>().dot(robot_lateral)) < 1e-12);
}

TEST(Car, DeterminantIsOne) {
  std::mt19937 rng(test::seed() + 4);
  const Car m(0.33, 0.42);
  for (int trial = 0; trial < 50; ++trial) {
    Vec q = randomVector(rng, 4, -1.0, 1.0);
    Mat B(4, 4);
    m.fields(q, B);
    EXPECT_NEAR(std::abs(B.determinant()), 1.0, 1e-12);
  }
}

TEST(FieldModel, ImitatesTheBuiltInTrailer) {
  const Trailer builtin(0.65, 0.90);
  FieldModel imitation("trailer_fd", 4, 2,
                       [&](const Vec& q) {
                         Mat B(4, 4);
                         builtin.fields(q, B);
                         return B;
                       },
                       {{"robot",
                         [](const Vec& q) {
                           return Pose2{Vec2(q[0], q[1]), q[2]};
                         }},
                        {"trailer",
                         [](const Vec& q) {
                           return Pose2{
                               Vec2(q[0] - 0.65 * std::cos(q[2]), q[1] - 0.65 * std::sin(q[2])),
                               q[2] + q[3]};
                         }}},
                       {2, 3});
  std::mt19937 rng(test::seed() + 5);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec q = randomVector(rng, 4, -2.0, 2.0), u = randomVector(rng, 4, -1.0, 1.0);
    Mat A1(4, 4), A2(4, 4);
    builtin.contractedJacobian(q, u, A1);
    imitation.contractedJacobian(q, u, A2);
    EXPECT_LT((A1 - A2).cwiseAbs().maxCoeff(), 1e-8);
  }
  EXPECT_EQ(findFrame(imitation, "trailer"), 1);
  EXPECT_THROW(FieldModel("bad", 3, 3, [](const Vec&) { return Mat::Identity(3, 3); }),
               std::invalid_argument);
}

// The registry (models.hpp): every entry makes its model from its parameters and reads them
// back, is found by name and by instance, and describes every input and coordinate; a model
// that is not built in is found by neither.
TEST(Registry, EveryModelIsDescribedWhole) {
  ASSERT_GE(builtInModels().size(), 3u);
  EXPECT_EQ(modelNames(), "unicycle, trailer or car");
  for (const ModelDescription& d : builtInModels()) {
    SCOPED_TRACE(d.name);
    EXPECT_EQ(findModel(d.name), &d);
    std::vector<double> values;
    for (const ModelParameter& p : d.parameters) {
      EXPECT_GE(p.default_value, p.min) << p.key;
      EXPECT_LT(p.default_value, p.max) << p.key;
      // Another value inside the range: it must come back as given.
      values.push_back(0.5 * (p.default_value + (p.kind == ModelParameter::Kind::Length
                                                     ? 2.0 * p.default_value
                                                     : 0.5 * p.max)));
    }
    const std::shared_ptr<KinematicModel> model = d.make(values);
    EXPECT_EQ(model->name(), d.name);
    EXPECT_TRUE(d.is(*model));
    EXPECT_EQ(describeModel(*model), &d);
    EXPECT_EQ(d.values(*model), values);
    for (std::size_t i = 0; i < values.size(); ++i)
      EXPECT_EQ(modelParameter(*model, d.parameters[i].key), values[i]);
    EXPECT_EQ(static_cast<int>(d.inputs.size()), model->n());
    EXPECT_EQ(static_cast<int>(d.coordinates.size()), model->n() - 2);
    ASSERT_FALSE(d.default_bodies.empty());
    for (const Body& b : d.default_bodies) EXPECT_LT(b.frame, model->frameCount());
    EXPECT_NE(d.planning, PlanningKind::None);
    for (int f = 1; f < model->frameCount(); ++f) {
      ASSERT_TRUE(d.trace_offset);
      EXPECT_GE(d.trace_offset(*model, f), 0.0);
    }
  }
  const auto field = twoTrailers();
  EXPECT_EQ(describeModel(*field), nullptr);
  EXPECT_EQ(planningKind(*field), PlanningKind::None);
  EXPECT_EQ(findModel("two_trailers"), nullptr);
  EXPECT_THROW(modelParameter(*field, "l_r"), std::invalid_argument);
  EXPECT_THROW(modelParameter(Unicycle(), "l_r"), std::invalid_argument);
}

}  // namespace
}  // namespace pathdeform
