#include "host/core/named_values.hpp"

#include <catch2/catch.hpp>

namespace {

enum class Shape { kDisk, kSquare, kStrip };

constexpr patchseg::NamedValue<Shape> kShapeNames[] = {
    {Shape::kDisk, "disk"}, {Shape::kSquare, "square"}, {Shape::kStrip, "strip"}};

}  // namespace

TEST_CASE("a name table maps both ways", "[core]") {
  for (const auto& entry : kShapeNames) {
    CHECK(patchseg::value_named(kShapeNames, entry.name, "shape") == entry.value);
    CHECK(std::string(patchseg::name_of(kShapeNames, entry.value)) == entry.name);
  }
  CHECK(std::string(patchseg::name_of(kShapeNames, static_cast<Shape>(7))) == "unknown");
}

TEST_CASE("an unknown name is an error that lists the known ones", "[core]") {
  CHECK_THROWS_WITH(patchseg::value_named(kShapeNames, "Disk", "shape"),
                    "unknown shape 'Disk' (expected disk, square or strip)");
  CHECK_THROWS_WITH(patchseg::value_named(kShapeNames, "", "shape"),
                    "unknown shape '' (expected disk, square or strip)");
  constexpr patchseg::NamedValue<Shape> kTwo[] = {{Shape::kDisk, "disk"}, {Shape::kStrip, "strip"}};
  CHECK_THROWS_WITH(patchseg::value_named(kTwo, "square", "shape"), "unknown shape 'square' (expected disk or strip)");
}
