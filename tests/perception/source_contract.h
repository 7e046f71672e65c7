// The test every SceneSource passes : from a source built over a known scene, every
// object of the truth comes back once, of the right class, within `tolerance` of its position.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include <placewise/perception/scene_source.h>

namespace placewise::perception::testing {

inline void ExpectSourceRecovers(const SceneSource& source, const scene::Scene& truth,
                                 double tolerance) {
  SCOPED_TRACE(source.Describe());
  const ImportedScene imported = source.Load();
  const scene::Scene& got = imported.scene;
  EXPECT_NEAR(got.table.size.x(), truth.table.size.x(), tolerance);
  EXPECT_NEAR(got.table.size.y(), truth.table.size.y(), tolerance);
  ASSERT_EQ(got.objects.size(), truth.objects.size());
  for (const scene::Object& want : truth.objects) {
    SCOPED_TRACE(want.id);
    const scene::Object* match = nullptr;
    double best = tolerance;
    for (const scene::Object& o : got.objects) {
      if (o.class_id != want.class_id) continue;
      const double d = (o.position - want.position).norm();
      if (d <= best) best = d, match = &o;
    }
    // What came back nearest, of any class, says how it went wrong.
    const scene::Object* nearest = nullptr;
    for (const scene::Object& o : got.objects) {
      if (!nearest || (o.position - want.position).norm() <
                          (nearest->position - want.position).norm())
        nearest = &o;
    }
    ASSERT_NE(match, nullptr) << "no " << want.class_id << " within " << tolerance << " m of "
                              << want.position.transpose() << "; nearest: "
                              << (nearest ? nearest->class_id + " at " +
                                                std::to_string(nearest->position.x()) + ", " +
                                                std::to_string(nearest->position.y())
                                          : std::string("nothing"))
                              << "; warnings: " << ::testing::PrintToString(imported.warnings);
    EXPECT_LE((match->FootprintCentroid() - want.FootprintCentroid()).norm(), tolerance);
  }
}

}  // namespace placewise::perception::testing
