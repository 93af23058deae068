// The convex parts of a hull set (one OBJ `o`/`g` per part, what `solidkit
// decompose` writes), as `solidkit contact` reads them: each part's hull as a
// contact shape. For the --all-pairs modes of solidkit_contact_bench and
// solidkit_contact_fcl, which must answer the same shapes.
#pragma once

#include <string>
#include <vector>

#include "core/base/tolerance.h"
#include "core/contact/convex_shape.h"
#include "core/decompose/score.h"
#include "io/mesh_io.h"

namespace solidkit::bench {

inline std::vector<ConvexShape> readContactParts(const std::string& path) {
    const io::ReadResult read = io::readMesh(path);
    PartHulls hulls = hullsOfParts(read.mesh, absoluteTolerance(bounds(read.mesh)));
    std::vector<ConvexShape> shapes;
    for (ConvexPolyhedron& h : hulls.hulls) shapes.push_back(makeConvexShape(std::move(h)));
    return shapes;  // flat parts are left out (a decomposition has none)
}

}  // namespace solidkit::bench
