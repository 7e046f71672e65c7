#include <placewise/arm/collision.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace placewise::arm {
namespace {

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

Eigen::Isometry3d At(const Eigen::Vector3d& p) { return At(p.x(), p.y(), p.z()); }

Eigen::Isometry3d Turned(const Eigen::Isometry3d& pose, double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d turned = pose;
  turned.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return turned;
}

// One moving body `probe` against whatever statics a test adds.
class OneProbe {
 public:
  explicit OneProbe(const std::vector<Primitive>& probe) { world.AddMoving("probe", probe); }
  bool Hits(const Eigen::Isometry3d& pose, Contact* contact = nullptr) const {
    return world.InCollision({pose}, contact);
  }
  CollisionWorld world;
};

// The table: 0.9 x 0.6 x 0.04 with its top at z = 0.
void AddTable(CollisionWorld& world) {
  world.AddStatic("table", {Primitive::Box({0.9, 0.6, 0.04})}, At(0, 0, -0.02));
}

TEST(CollisionWorld, BoxesTouchingCollideApartDoNot) {
  OneProbe w({Primitive::Box({1, 1, 1})});
  w.world.AddStatic("block", {Primitive::Box({1, 1, 1})}, Eigen::Isometry3d::Identity());
  Contact contact;
  EXPECT_TRUE(w.Hits(At(0.999, 0, 0), &contact));
  EXPECT_EQ(contact.a, "probe");
  EXPECT_EQ(contact.b, "block");
  EXPECT_TRUE(w.Hits(At(1.0, 0.3, 0.2)));  // face to face, touching
  EXPECT_TRUE(w.Hits(At(0, 0, -1.0)));
  EXPECT_FALSE(w.Hits(At(1.001, 0, 0)));
  EXPECT_FALSE(w.Hits(At(0.3, 1.001, -0.4)));
  // Turned 45° about z, the probe's edge reaches 1/√2 towards the block.
  const double edge = std::sqrt(0.5);
  EXPECT_TRUE(w.Hits(Turned(At(0.5 + edge - 0.001, 0, 0), M_PI / 4, Eigen::Vector3d::UnitZ())));
  EXPECT_FALSE(w.Hits(Turned(At(0.5 + edge + 0.001, 0, 0), M_PI / 4, Eigen::Vector3d::UnitZ())));
}

TEST(CollisionWorld, SphereAgainstBoxFaceAndCorner) {
  OneProbe w({Primitive::Sphere(0.05)});
  w.world.AddStatic("block", {Primitive::Box({0.2, 0.2, 0.2})}, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(w.Hits(At(0.149, 0, 0)));
  EXPECT_FALSE(w.Hits(At(0.151, 0, 0)));
  // Along the diagonal from the corner (0.1, 0.1, 0.1): the distance is to the corner point.
  const Eigen::Vector3d corner(0.1, 0.1, 0.1);
  const Eigen::Vector3d out = Eigen::Vector3d::Ones().normalized();
  EXPECT_TRUE(w.Hits(At(corner + 0.049 * out)));
  EXPECT_FALSE(w.Hits(At(corner + 0.051 * out)));
}

TEST(CollisionWorld, CylinderSidesTopAndRim) {
  OneProbe w({Primitive::Sphere(0.02)});
  // Standing can: radius 0.05, height 0.2, centred at the origin, axis z.
  w.world.AddStatic("can", {Primitive::Cylinder(0.05, 0.2)}, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(w.Hits(At(0, 0, 0.119)));
  EXPECT_FALSE(w.Hits(At(0, 0, 0.121)));
  EXPECT_TRUE(w.Hits(At(0, 0.069, 0)));
  EXPECT_FALSE(w.Hits(At(0, 0.071, 0)));
  const Eigen::Vector3d out = Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_TRUE(w.Hits(At(0.069 * out)));
  EXPECT_FALSE(w.Hits(At(0.071 * out)));
  // Diagonally off the rim (0.05, 0, 0.1): a box around the can would be hit, the can is not.
  const Eigen::Vector3d rim(0.05, 0, 0.1);
  const Eigen::Vector3d diagonal = Eigen::Vector3d(1, 0, 1).normalized();
  EXPECT_TRUE(w.Hits(At(rim + 0.019 * diagonal)));
  EXPECT_FALSE(w.Hits(At(rim + 0.021 * diagonal)));

  // A cylinder turned to lie along x, radius 0.03 and length 0.4, against the table.
  OneProbe lying(
      {Primitive::Cylinder(0.03, 0.4, Turned(At(0, 0, 0), M_PI / 2, Eigen::Vector3d::UnitY()))});
  AddTable(lying.world);
  EXPECT_TRUE(lying.Hits(At(0, 0, 0.029)));
  EXPECT_FALSE(lying.Hits(At(0, 0, 0.031)));
  // Beyond the table's +x edge (0.45), the cylinder's flat end reaches 0.2 further.
  EXPECT_TRUE(lying.Hits(At(0.649, 0, 0)));
  EXPECT_FALSE(lying.Hits(At(0.651, 0, 0)));
}

TEST(CollisionWorld, CapsuleCapsAndSides) {
  // A link: capsule radius 0.04, length 0.3 between the caps' centres, along local z.
  OneProbe w({Primitive::Capsule(0.04, 0.3)});
  w.world.AddStatic("ball", {Primitive::Sphere(0.05)}, At(0, 0, 0));
  EXPECT_TRUE(w.Hits(At(0.089, 0, 0.1)));  // beside the shaft
  EXPECT_FALSE(w.Hits(At(0.091, 0, 0.1)));
  EXPECT_TRUE(w.Hits(At(0, 0, 0.239)));  // on the cap: 0.15 + 0.04 + 0.05
  EXPECT_FALSE(w.Hits(At(0, 0, 0.241)));
  // Diagonally off the cap: the distance is to the cap's centre, (0, 0, 0.15) in the probe.
  const Eigen::Vector3d diagonal = Eigen::Vector3d(1, 0, 1).normalized();
  const Eigen::Vector3d cap_centre(0, 0, 0.15);
  EXPECT_TRUE(w.Hits(At(-0.089 * diagonal - cap_centre)));
  EXPECT_FALSE(w.Hits(At(-0.091 * diagonal - cap_centre)));

  // Lying along x over the table.
  OneProbe lying(
      {Primitive::Capsule(0.02, 0.3, Turned(At(0, 0, 0), M_PI / 2, Eigen::Vector3d::UnitY()))});
  AddTable(lying.world);
  EXPECT_TRUE(lying.Hits(At(0.1, 0.1, 0.019)));
  EXPECT_FALSE(lying.Hits(At(0.1, 0.1, 0.021)));
}

TEST(CollisionWorld, ConvexHullOfTetrahedronPoints) {
  // Corners of a tetrahedron plus an interior point, a point on its slanted face and a
  // duplicate: the shape is the tetrahedron.
  std::vector<Eigen::Vector3d> points = {{0, 0, 0},       {1, 0, 0},       {0, 1, 0}, {0, 0, 1},
                                         {0.1, 0.1, 0.1}, {0.3, 0.3, 0.4}, {1, 0, 0}};
  OneProbe w({Primitive::Sphere(0.1)});
  w.world.AddStatic("wedge", {Primitive::Convex(points)}, Eigen::Isometry3d::Identity());
  // Out of the slanted face x + y + z = 1 along its normal from the face's centroid.
  const Eigen::Vector3d centroid = Eigen::Vector3d::Constant(1.0 / 3.0);
  const Eigen::Vector3d normal = Eigen::Vector3d::Ones().normalized();
  EXPECT_TRUE(w.Hits(At(centroid + 0.099 * normal)));
  EXPECT_FALSE(w.Hits(At(centroid + 0.101 * normal)));
  // Below the bottom face z = 0, and off the corner (1, 0, 0) along +x.
  EXPECT_TRUE(w.Hits(At(0.2, 0.2, -0.099)));
  EXPECT_FALSE(w.Hits(At(0.2, 0.2, -0.101)));
  EXPECT_TRUE(w.Hits(At(1.099, 0, 0)));
  EXPECT_FALSE(w.Hits(At(1.101, 0, 0)));
  // Inside the hull, near the interior point: deep contact.
  EXPECT_TRUE(w.Hits(At(0.2, 0.2, 0.2)));
}

TEST(CollisionWorld, ConvexCubeCloudBehavesLikeTheBox) {
  // A cube's corners, face centres, edge midpoints and random interior points (a cloud).
  std::vector<Eigen::Vector3d> cloud;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) cloud.emplace_back(0.1 * x, 0.1 * y, 0.1 * z);
    }
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> inside(-0.099, 0.099);
  for (int i = 0; i < 300; ++i) cloud.emplace_back(inside(rng), inside(rng), inside(rng));
  OneProbe hull({Primitive::Sphere(0.03)});
  hull.world.AddStatic("cube", {Primitive::Convex(cloud, At(0.2, 0, 0.1))}, At(0, 0.1, 0));
  OneProbe box({Primitive::Sphere(0.03)});
  box.world.AddStatic("cube", {Primitive::Box({0.2, 0.2, 0.2}, At(0.2, 0, 0.1))}, At(0, 0.1, 0));
  std::uniform_real_distribution<double> around(-0.2, 0.2);
  int hits = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Isometry3d probe = At(0.2 + around(rng), 0.1 + around(rng), 0.1 + around(rng));
    ASSERT_EQ(hull.Hits(probe), box.Hits(probe)) << probe.translation().transpose();
    hits += box.Hits(probe);
  }
  EXPECT_GT(hits, 50);
  EXPECT_LT(hits, 350);
}

TEST(CollisionWorld, ConvexHullOfSphereSamples) {
  // 500 points on a unit sphere: the hull lies inside the sphere and contains most of it.
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 500; ++i) {
    points.push_back(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized());
  }
  OneProbe w({Primitive::Sphere(0.05)});
  w.world.AddStatic("ball", {Primitive::Convex(points)}, Eigen::Isometry3d::Identity());
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d direction =
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    EXPECT_FALSE(w.Hits(At(1.051 * direction)));
    EXPECT_TRUE(w.Hits(At(0.95 * direction)));
  }
}

TEST(CollisionWorld, LinkCapsulePushedThroughAnObject) {
  CollisionWorld world;
  AddTable(world);
  // A can on the table: radius 0.04, height 0.12, at (0.2, 0).
  world.AddStatic("002_master_chef_can", {Primitive::Cylinder(0.04, 0.12)}, At(0.2, 0, 0.06));
  // A forearm: capsule radius 0.03, length 0.25, horizontal along x, 6 cm above the table.
  const int forearm = world.AddMoving(
      "panda_link5",
      {Primitive::Capsule(0.03, 0.25, Turned(At(0, 0, 0), M_PI / 2, Eigen::Vector3d::UnitY()))});
  ASSERT_EQ(forearm, 0);
  int hits = 0;
  for (double y = -0.3; y <= 0.3 + 1e-12; y += 0.005) {
    Contact contact;
    const bool hit = world.InCollision({At(0.2, y, 0.06)}, &contact);
    const double gap = std::abs(y) - 0.07;  // centre distance minus both radii
    if (std::abs(gap) < 1e-4) continue;     // right at the surface
    EXPECT_EQ(hit, gap < 0) << "y = " << y;
    if (hit) {
      EXPECT_EQ(contact.a, "panda_link5");
      EXPECT_EQ(contact.b, "002_master_chef_can");
    }
    hits += hit;
  }
  EXPECT_GT(hits, 20);
  // Lowered onto the table instead.
  Contact contact;
  EXPECT_TRUE(world.InCollision({At(-0.2, 0.0, 0.029)}, &contact));
  EXPECT_EQ(contact.b, "table");
}

TEST(CollisionWorld, HeldObjectThroughTheTable) {
  CollisionWorld world;
  AddTable(world);
  const int hand = world.AddMoving("panda_hand", {Primitive::Box({0.06, 0.2, 0.06})});
  // The held object starts as a placeholder: it collides with nothing.
  const int held = world.AddMoving("held", {});
  EXPECT_EQ(world.moving_count(), 2);
  // The hand at hand_z; the held can below it, touching it, its bottom at hand_z − 0.13.
  auto poses = [](double hand_z) {
    return std::vector<Eigen::Isometry3d>{At(0, 0, hand_z), At(0, 0, hand_z - 0.08)};
  };
  EXPECT_FALSE(world.InCollision(poses(0.05)));
  world.SetMovingShapes(held, {Primitive::Cylinder(0.03, 0.1)});
  world.Allow("panda_hand", "held");  // the grasped object touches the fingers
  Contact contact;
  EXPECT_TRUE(world.InCollision(poses(0.05), &contact));  // bottom at -0.08: in the table
  EXPECT_EQ(contact.a, "held");
  EXPECT_EQ(contact.b, "table");
  EXPECT_TRUE(world.InCollision(poses(0.129)));
  EXPECT_FALSE(world.InCollision(poses(0.131)));
  world.SetMovingShapes(held, {});
  EXPECT_FALSE(world.InCollision(poses(0.05)));
  EXPECT_THROW(world.SetMovingShapes(2, {}), std::out_of_range);
  (void)hand;
}

TEST(CollisionWorld, AllowAndDisallow) {
  CollisionWorld world;
  world.AddStatic("013_apple", {Primitive::Sphere(0.035)}, At(0.3, 0, 0.035));
  world.AddStatic("024_bowl", {Primitive::Cylinder(0.08, 0.05)}, At(0.3, 0.2, 0.025));
  world.AddMoving("panda_leftfinger", {Primitive::Box({0.02, 0.02, 0.05})});
  world.AddMoving("panda_rightfinger", {Primitive::Box({0.02, 0.02, 0.05})});
  const std::vector<Eigen::Isometry3d> grasp = {At(0.3, 0.04, 0.035), At(0.3, -0.04, 0.035)};
  Contact contact;
  ASSERT_TRUE(world.InCollision(grasp, &contact));
  EXPECT_EQ(contact.b, "013_apple");
  world.Allow("013_apple", "panda_leftfinger");  // either order
  world.Allow("panda_rightfinger", "013_apple");
  EXPECT_FALSE(world.InCollision(grasp));
  world.Disallow("panda_leftfinger", "013_apple");
  ASSERT_TRUE(world.InCollision(grasp, &contact));
  EXPECT_EQ(contact.a, "panda_leftfinger");
  world.Allow("013_apple", "panda_leftfinger");

  // The other statics are still checked, and so are moving bodies against each other.
  EXPECT_TRUE(world.InCollision({At(0.3, 0.2, 0.06), At(0.3, -0.04, 0.035)}, &contact));
  EXPECT_EQ(contact.b, "024_bowl");
  EXPECT_TRUE(world.InCollision({At(0.0, 0.0, 0.3), At(0.0, 0.01, 0.3)}, &contact));
  EXPECT_EQ(contact.a, "panda_leftfinger");
  EXPECT_EQ(contact.b, "panda_rightfinger");
  world.Allow("panda_leftfinger", "panda_rightfinger");
  EXPECT_FALSE(world.InCollision({At(0.0, 0.0, 0.3), At(0.0, 0.01, 0.3)}));

  // An allowance named before its body exists applies once it is added.
  world.Allow("panda_rightfinger", "025_mug");
  world.AddStatic("025_mug", {Primitive::Cylinder(0.04, 0.1)}, At(0.0, 0.0, 0.3));
  EXPECT_TRUE(world.InCollision({At(0.0, 0.0, 0.3), At(0.3, 0.8, 0.3)}, &contact));
  EXPECT_EQ(contact.a, "panda_leftfinger");
  EXPECT_FALSE(world.InCollision({At(0.3, 0.8, 0.3), At(0.0, 0.0, 0.3)}));
}

TEST(CollisionWorld, StaticsAreReplacedAndRemoved) {
  OneProbe w({Primitive::Sphere(0.05)});
  w.world.AddStatic("box_a", {Primitive::Box({0.1, 0.1, 0.1})}, At(0, 0, 0));
  EXPECT_TRUE(w.world.HasStatic("box_a"));
  EXPECT_FALSE(w.world.HasStatic("box_b"));
  EXPECT_TRUE(w.Hits(At(0, 0, 0)));
  w.world.AddStatic("box_a", {Primitive::Box({0.1, 0.1, 0.1})}, At(1, 0, 0));  // moved
  EXPECT_FALSE(w.Hits(At(0, 0, 0)));
  EXPECT_TRUE(w.Hits(At(1, 0, 0)));
  w.world.RemoveStatic("box_a");
  EXPECT_FALSE(w.world.HasStatic("box_a"));
  EXPECT_FALSE(w.Hits(At(1, 0, 0)));
  w.world.RemoveStatic("box_a");  // removing what is not there is a no-op
  // Several primitives per body, each under its own origin.
  w.world.AddStatic("table_with_leg",
                    {Primitive::Box({0.9, 0.6, 0.04}, At(0, 0, -0.02)),
                     Primitive::Cylinder(0.02, 0.7, At(0.4, 0.25, -0.39))},
                    At(0, 0, 0));
  EXPECT_TRUE(w.Hits(At(0.4, 0.25, -0.5)));
  EXPECT_FALSE(w.Hits(At(0.0, 0.0, -0.5)));
}

TEST(CollisionWorld, PaddingCountsNearShapesAsColliding) {
  OneProbe w({Primitive::Box({0.1, 0.1, 0.1})});
  w.world.AddStatic("block", {Primitive::Box({0.1, 0.1, 0.1})}, At(0, 0, 0));
  const Eigen::Isometry3d apart = At(0.105, 0, 0);  // 5 mm face to face
  EXPECT_FALSE(w.Hits(apart));
  w.world.set_padding(0.004);
  EXPECT_FALSE(w.Hits(apart));
  w.world.set_padding(0.006);
  EXPECT_TRUE(w.Hits(apart));
  // Corner to corner, 6 mm apart along x and along y: 8.49 mm. Growing the boxes as boxes
  // would make them collide from a padding of 6 mm; the distance check makes it exact.
  const Eigen::Isometry3d corners = At(0.106, 0.106, 0);
  w.world.set_padding(0.0084);
  EXPECT_FALSE(w.Hits(corners));
  w.world.set_padding(0.0086);
  EXPECT_TRUE(w.Hits(corners));
  w.world.set_padding(0.0);
  EXPECT_FALSE(w.Hits(corners));
  EXPECT_THROW(w.world.set_padding(-0.01), std::invalid_argument);

  // Padding applies to shapes added later, to spheres and capsules, and between moving bodies.
  CollisionWorld world;
  world.set_padding(0.01);
  world.AddStatic("ball", {Primitive::Sphere(0.05)}, At(0, 0, 0));
  world.AddMoving("link", {Primitive::Capsule(0.02, 0.2)});
  world.AddMoving("other", {Primitive::Convex({{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}})});
  const Eigen::Isometry3d far = At(5, 5, 5);
  EXPECT_TRUE(world.InCollision({At(0.079, 0, 0), far}));
  EXPECT_FALSE(world.InCollision({At(0.081, 0, 0), far}));
  // The tetrahedron's face x = 0 (its local frame) faces the link's side at x = 1.02.
  EXPECT_TRUE(world.InCollision({At(1, 0, 0), At(1.029, 0, 0)}));
  EXPECT_FALSE(world.InCollision({At(1, 0, 0), At(1.031, 0, 0)}));
}

TEST(CollisionWorld, StaticDistance) {
  CollisionWorld world;
  const int probe = world.AddMoving("probe", {Primitive::Sphere(0.05)});
  const int empty = world.AddMoving("placeholder", {});
  EXPECT_EQ(world.StaticDistance(probe, At(0, 0, 0)), std::numeric_limits<double>::infinity());
  world.AddStatic("block", {Primitive::Box({0.2, 0.2, 0.2})}, At(0, 0, 0));
  world.AddStatic("ball", {Primitive::Sphere(0.1)}, At(0, 1, 0));
  EXPECT_NEAR(world.StaticDistance(probe, At(0.5, 0, 0)), 0.35, 1e-5);
  EXPECT_NEAR(world.StaticDistance(probe, At(0, 0.7, 0)), 0.15, 1e-5);  // the ball is nearer
  const Eigen::Vector3d corner(0.1, 0.1, 0.1);
  EXPECT_NEAR(world.StaticDistance(probe, At(corner + 0.2 * Eigen::Vector3d::Ones().normalized())),
              0.15, 1e-5);
  EXPECT_EQ(world.StaticDistance(probe, At(0.05, 0, 0)), 0.0);  // overlapping
  world.Allow("probe", "block");
  EXPECT_NEAR(world.StaticDistance(probe, At(0.5, 0, 0)), std::sqrt(0.25 + 1.0) - 0.15, 1e-5);
  EXPECT_EQ(world.StaticDistance(empty, At(0, 0, 0)), std::numeric_limits<double>::infinity());
  EXPECT_THROW((void)world.StaticDistance(5, At(0, 0, 0)), std::out_of_range);
}

TEST(CollisionWorld, DegeneratePrimitivesAreRejected) {
  CollisionWorld world;
  auto rejects = [&](const Primitive& p, const std::string& fragment) {
    try {
      world.AddStatic("bad_object", {p}, Eigen::Isometry3d::Identity());
      ADD_FAILURE() << "accepted: " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("bad_object"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  rejects(Primitive::Box({0.1, 0.0, 0.1}), "box");
  rejects(Primitive::Box({0.1, -0.1, 0.1}), "box");
  rejects(Primitive::Cylinder(-0.1, 0.2), "cylinder");
  rejects(Primitive::Capsule(0.1, 0.0), "capsule");
  rejects(Primitive::Sphere(std::nan("")), "sphere");
  rejects(Primitive::Sphere(0.0), "sphere");
  rejects(Primitive::Convex({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), "4 non-coplanar");
  std::vector<Eigen::Vector3d> flat;
  for (int i = 0; i < 10; ++i) flat.emplace_back(std::cos(i), std::sin(i), 0.2);
  rejects(Primitive::Convex(flat), "4 non-coplanar");
  rejects(Primitive::Convex({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}}),
          "4 non-coplanar");
  EXPECT_FALSE(world.HasStatic("bad_object"));
  EXPECT_THROW(world.AddMoving("bad_link", {Primitive::Capsule(0.0, 0.2)}), std::invalid_argument);
  EXPECT_EQ(world.moving_count(), 0);

  world.AddMoving("link", {Primitive::Sphere(0.1)});
  EXPECT_THROW((void)world.InCollision({}), std::invalid_argument);  // one pose per body
  Eigen::Isometry3d broken = At(0, 0, 0);
  broken.translation().x() = std::nan("");
  EXPECT_THROW((void)world.InCollision({broken}), std::invalid_argument);
}

TEST(CollisionWorld, MovesWithTheWorld) {
  CollisionWorld a;
  a.AddStatic("block", {Primitive::Box({0.1, 0.1, 0.1})}, At(0, 0, 0));
  a.AddMoving("probe", {Primitive::Sphere(0.05)});
  CollisionWorld b = std::move(a);
  EXPECT_TRUE(b.InCollision({At(0.05, 0, 0)}));
  EXPECT_FALSE(b.InCollision({At(0.5, 0, 0)}));
}

}  // namespace
}  // namespace placewise::arm
