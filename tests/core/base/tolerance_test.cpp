// The tolerance rule (relative to the bounding-box diagonal, never to the
// largest coordinate) and the coordinate range of the exact predicates.
#include "core/base/tolerance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/base/coordinate_range.h"

namespace solidkit {
namespace {

TEST(Tolerance, RelativeToTheDiagonalAndUnmovedByTheOrigin) {
    Aabb box;
    box.grow({0, 0, 0});
    box.grow({3, 4, 12});  // diagonal 13
    EXPECT_DOUBLE_EQ(absoluteTolerance(box, 1e-3), 13e-3);
    EXPECT_DOUBLE_EQ(absoluteTolerance(box), 13 * kDefaultRelTol);
    Aabb moved;
    moved.grow({1024, 1024, 1024});
    moved.grow({1027, 1028, 1036});  // the same box, far from the origin
    EXPECT_DOUBLE_EQ(absoluteTolerance(moved, 1e-3), 13e-3);
    Aabb point;
    point.grow({5, 5, 5});
    EXPECT_EQ(absoluteTolerance(point), 0.0);
}

TEST(CoordinateRange, ZeroAndTheDocumentedBoundsOnly) {
    EXPECT_TRUE(inCoordinateRange(0.0));
    EXPECT_TRUE(inCoordinateRange(-0.0));
    EXPECT_TRUE(inCoordinateRange(kMaxCoordinate));
    EXPECT_TRUE(inCoordinateRange(-kMaxCoordinate));
    EXPECT_TRUE(inCoordinateRange(kMinNonzeroCoordinate));
    EXPECT_TRUE(inCoordinateRange(-1.5));
    EXPECT_FALSE(inCoordinateRange(std::nextafter(kMaxCoordinate, INFINITY)));
    EXPECT_FALSE(inCoordinateRange(std::nextafter(kMinNonzeroCoordinate, 0.0)));
    EXPECT_FALSE(inCoordinateRange(-1e-300));
    EXPECT_FALSE(inCoordinateRange(std::numeric_limits<double>::infinity()));
    EXPECT_FALSE(inCoordinateRange(std::numeric_limits<double>::quiet_NaN()));
}

}  // namespace
}  // namespace solidkit
