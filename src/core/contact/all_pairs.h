// Every pair of a set of convex parts (a decomposition, an assembly): which
// overlap, which touch, which lie within a margin of each other, by the
// core's tree over the parts' boxes (the broad phase) and contact() on the
// pairs whose boxes meet (the narrow phase).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/math.h"
#include "core/contact/contact.h"
#include "core/contact/convex_shape.h"

namespace solidkit {

struct PartContact {
    uint32_t a = 0, b = 0;  // the parts, a < b
    Contact contact;
};

struct AllPairs {
    size_t candidates = 0;            // pairs whose boxes (grown by the margin and the tolerance) meet
    std::vector<PartContact> near;    // of those, the pairs that overlap, touch or are apart by at most the margin, by (a, b)
    size_t gjk_exhausted = 0;         // candidates given a full contact whose GJK reached its iteration limit
};

// Every pair of `parts`, all placed by `pose`: the boxes are the posed
// corners' boxes, each grown by half the margin plus its own contact
// tolerance, so that no pair within the margin or touching is left out by
// the broad phase. A candidate that a support point proves farther apart
// than the margin (plus the tolerance) is dropped there, and the others get
// a full contact(), in one GJK run (contactWithin). The narrow phase runs on up to `threads` threads (0:
// one per core); the answer does not depend on the count.
AllPairs allPairs(std::span<const ConvexShape> parts, const AffineMap& pose, double margin,
                  const ContactOptions& options = {}, int threads = 0);

}  // namespace solidkit
