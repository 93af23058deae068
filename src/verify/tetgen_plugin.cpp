// The TetGen module (libsolidkit-tetgen.so): TetGen's tetrahedralization and
// the volume integrals over its tetrahedra, behind one extern "C" entry point
// on plain data (tetgen_attempt.h), loaded only by `massprops --verify tetgen`
// (core/base/plugin.h says why). The only code in solidkit that includes
// tetgen.h (AGPL-3.0; README "Licence"). The method: tetgen_volume.cpp.
#define TETLIBRARY
#include <tetgen.h>

#include <algorithm>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "core/base/summation.h"
#include "verify/tetgen_attempt.h"

namespace solidkit::verify {
namespace {

void fillInput(const TetgenSurface& s, tetgenio& in) {
    in.firstnumber = 0;
    in.numberofpoints = static_cast<int>(s.point_count);
    in.pointlist = new REAL[s.point_count * 3];
    for (size_t i = 0; i < s.point_count; ++i)
        for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = s.points[3 * i + k];
    in.numberoffacets = static_cast<int>(s.face_count);
    in.facetlist = new tetgenio::facet[s.face_count];
    for (size_t f = 0; f < s.face_count; ++f) {
        tetgenio::facet& facet = in.facetlist[f];
        tetgenio::init(&facet);
        facet.numberofpolygons = 1;
        facet.polygonlist = new tetgenio::polygon[1];
        tetgenio::init(&facet.polygonlist[0]);
        facet.polygonlist[0].numberofvertices = 3;
        facet.polygonlist[0].vertexlist = new int[3];
        for (int k = 0; k < 3; ++k) facet.polygonlist[0].vertexlist[k] = static_cast<int>(s.faces[3 * f + k]);
    }
}

RawMoments integrateTetrahedra(const tetgenio& out, Vec3 r) {
    CompensatedSum vol, m1[3], m2[6];
    const int corners = out.numberofcorners;
    for (int t = 0; t < out.numberoftetrahedra; ++t) {
        Vec3 p[4];
        for (int k = 0; k < 4; ++k) {
            const REAL* q = out.pointlist + 3 * out.tetrahedronlist[t * corners + k];
            p[k] = Vec3{q[0], q[1], q[2]} - r;
        }
        const double v = dot(p[1] - p[0], cross(p[2] - p[0], p[3] - p[0])) / 6;
        const Vec3 s = p[0] + p[1] + p[2] + p[3];
        vol.add(v);
        for (int k = 0; k < 3; ++k) m1[k].add(v * s[k] / 4);
        auto second = [&](int i, int j) {
            double sum = s[i] * s[j];
            for (const Vec3& q : p) sum += q[i] * q[j];
            return v / 20 * sum;
        };
        m2[0].add(second(0, 0));
        m2[1].add(second(1, 1));
        m2[2].add(second(2, 2));
        m2[3].add(second(0, 1));
        m2[4].add(second(0, 2));
        m2[5].add(second(1, 2));
    }
    RawMoments moments;
    moments.reference = r;
    moments.volume = vol.value();
    moments.first = {m1[0].value(), m1[1].value(), m1[2].value()};
    for (int k = 0; k < 6; ++k) moments.second[k] = m2[k].value();
    return moments;
}

// A run: tetrahedralize, then integrate or list intersections.
// note: tetgenio objects are never destroyed here: after TetGen throws, their
// destructors can free invalid pointers, and the child exits right after anyway.
TetgenAttempt tetgenRun(const TetgenSurface& surface, const char* switches) {
    TetgenAttempt a;
    auto* in = new tetgenio;
    auto* out = new tetgenio;
    fillInput(surface, *in);
    std::string sw(switches);
    try {
        tetrahedralize(sw.data(), in, out);
    } catch (int code) {
        a.status = code > 0 ? code : 2;
        return a;
    } catch (...) {
        a.status = -2;
        return a;
    }
    if (sw.find('d') != std::string::npos) {
        std::map<std::array<uint32_t, 3>, uint32_t> by_corners;
        for (size_t f = 0; f < surface.face_count; ++f) {
            std::array<uint32_t, 3> key{surface.faces[3 * f], surface.faces[3 * f + 1], surface.faces[3 * f + 2]};
            std::sort(key.begin(), key.end());
            by_corners.emplace(key, surface.source[f]);
        }
        std::vector<uint32_t> found;
        for (int f = 0; f < out->numberoftrifaces; ++f) {
            std::array<uint32_t, 3> key;
            for (int k = 0; k < 3; ++k) key[k] = static_cast<uint32_t>(out->trifacelist[3 * f + k]);
            std::sort(key.begin(), key.end());
            const auto it = by_corners.find(key);
            if (it != by_corners.end()) found.push_back(it->second);
        }
        std::sort(found.begin(), found.end());
        found.erase(std::unique(found.begin(), found.end()), found.end());
        a.intersecting = found.size();
        for (size_t i = 0; i < found.size() && i < kMaxNamedFaces; ++i) a.named[i] = found[i];
        return a;
    }
    Aabb box;
    for (size_t i = 0; i < surface.point_count; ++i)
        box.grow({surface.points[3 * i], surface.points[3 * i + 1], surface.points[3 * i + 2]});
    a.moments = integrateTetrahedra(*out, (box.lo + box.hi) * 0.5);
    a.tetrahedra = static_cast<size_t>(out->numberoftetrahedra);
    a.steiner_points = static_cast<size_t>(std::max(0, out->numberofpoints - in->numberofpoints));
    return a;
}

}  // namespace
}  // namespace solidkit::verify

// Runs in the child process tetgen_volume.cpp forks: it never throws (TetGen's
// own exceptions, and any other, become a status).
extern "C" __attribute__((visibility("default"))) void solidkit_tetgen_attempt(
    const solidkit::verify::TetgenSurface* surface, const char* switches, solidkit::verify::TetgenAttempt* out) {
    try {
        *out = solidkit::verify::tetgenRun(*surface, switches);
    } catch (...) {
        *out = {};
        out->status = -2;
    }
}
