// Volume integrals over a TetGen tetrahedralization (Si 2015, "TetGen, a
// Delaunay-based quality tetrahedral mesh generator", ACM TOMS 41(2)).
//
// 1. Weld the surface at the tolerance, drop collapsed and repeated faces, and
//    give TetGen one triangular facet per face.
// 2. tetrahedralize("pYzQ"): a constrained Delaunay tetrahedralization of the
//    PLC that keeps the surface exactly as given ("Y"), exterior removed, no
//    quality refinement; its tetrahedra tile the same polyhedron, so the two
//    routes agree to rounding. Where "Y" fails or does not finish, "pzQ" lets
//    TetGen add Steiner points on the boundary, which moves it slightly.
//    TetGen runs in a child process with a time limit, from its own module
//    (tetgen_plugin.cpp, loaded on first use: core/base/plugin.h).
// 3. For each tetrahedron p0..p3 (relative to a reference point r): volume
//    V = det[p1-p0, p2-p0, p3-p0]/6, first moment V·(p0+p1+p2+p3)/4, second
//    moment V/20·(Σ pᵢpᵢᵀ + (Σ pᵢ)(Σ pᵢ)ᵀ), summed with compensation. These are
//    formulas of the solid, not of its surface: the check is independent of
//    core/mass/mass.cpp's signed-tetrahedra fan.
// 4. When TetGen reports a self-intersection, run its detector ("d") to list the
//    intersecting faces, mapped back to the caller's triangle indices.
#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

#include "core/base/error.h"
#include "core/base/plugin.h"
#include "core/mesh/topology.h"
#include "verify/tetgen_attempt.h"
#include "verify/tetgen_volume.h"

namespace solidkit::verify {
namespace {

struct CleanSurface {
    std::vector<Vec3> points;
    std::vector<Triangle> faces;
    std::vector<uint32_t> source;  // mesh triangle of each face
};

CleanSurface cleanSurface(const Mesh& mesh, double weld_tolerance) {
    const Weld weld = weldPositions(mesh.positions, weld_tolerance);
    CleanSurface s;
    std::vector<uint32_t> index(mesh.positions.size(), UINT32_MAX);
    std::map<std::array<uint32_t, 3>, uint32_t> seen;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        Triangle f;
        for (int k = 0; k < 3; ++k) {
            const uint32_t rep = weld.representative[mesh.triangles[t][k]];
            if (index[rep] == UINT32_MAX) {
                index[rep] = static_cast<uint32_t>(s.points.size());
                s.points.push_back(mesh.positions[rep]);
            }
            f[k] = index[rep];
        }
        if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) continue;
        std::array<uint32_t, 3> key{f[0], f[1], f[2]};
        std::sort(key.begin(), key.end());
        if (!seen.emplace(key, static_cast<uint32_t>(t)).second) continue;
        s.faces.push_back(f);
        s.source.push_back(static_cast<uint32_t>(t));
    }
    return s;
}

std::string whyRejected(int code) {
    switch (code) {
        case 1: return "TetGen ran out of memory";
        case 2: return "TetGen hit an internal error";
        case 3: return "TetGen found a self-intersection";
        case 4: return "TetGen found an input feature smaller than its tolerance";
        case 5: return "TetGen found two facets too close to each other";
        case 10: return "TetGen rejected the input";
    }
    return "TetGen failed with code " + std::to_string(code);
}

// Runs TetGen (the module's entry point, `run`) in a forked child, so that a
// surface on which it does not finish (seen: "pY" on the Menger sponge of the
// corpus) cannot hang solidkit, and a crash inside it cannot take solidkit
// down. The child sends a TetgenAttempt back through a pipe; after
// `timeout_s` it is killed.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Triangle) == 3 * sizeof(uint32_t),
              "the module reads the surface's points and faces as flat arrays");

TetgenAttempt runTetgen(TetgenAttemptFunction run, const CleanSurface& surface, const char* switches, double timeout_s) {
    int fds[2];
    if (::pipe(fds) != 0) throw Error(Errc::Internal, "pipe() failed for the TetGen cross-check");
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw Error(Errc::Internal, "fork() failed for the TetGen cross-check");
    if (pid == 0) {
        ::close(fds[0]);
        // The child's stdout and stderr go nowhere: when TetGen dies, glibc's abort
        // message must not reach the user; the parent reports instead.
        const int null_fd = ::open("/dev/null", O_WRONLY);
        if (null_fd >= 0) {
            ::dup2(null_fd, 1);
            ::dup2(null_fd, 2);
        }
        const TetgenSurface plain{&surface.points[0].x, surface.points.size(), surface.faces[0].data(),
                                  surface.source.data(), surface.faces.size()};
        TetgenAttempt a;
        run(&plain, switches, &a);
        const char* p = reinterpret_cast<const char*>(&a);
        size_t left = sizeof a;
        while (left > 0) {
            const ssize_t n = ::write(fds[1], p, left);
            if (n <= 0) break;
            p += n;
            left -= static_cast<size_t>(n);
        }
        ::_exit(0);
    }
    ::close(fds[1]);
    TetgenAttempt a;
    a.status = -2;
    std::string bytes;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (bytes.size() < sizeof(TetgenAttempt)) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) break;
        pollfd pfd{fds[0], POLLIN, 0};
        const int ready = ::poll(&pfd, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
        if (ready < 0 && errno == EINTR) continue;
        if (ready <= 0) continue;
        char buf[4096];
        const ssize_t n = ::read(fds[0], buf, sizeof buf);
        if (n <= 0) break;
        bytes.append(buf, static_cast<size_t>(n));
    }
    ::close(fds[0]);
    int wstatus = 0;
    if (bytes.size() < sizeof(TetgenAttempt)) {
        ::kill(pid, SIGKILL);
        a.status = std::chrono::steady_clock::now() >= deadline ? -1 : -2;
    } else {
        std::memcpy(&a, bytes.data(), sizeof a);
    }
    ::waitpid(pid, &wstatus, 0);
    return a;
}

}  // namespace

TetgenVolume tetgenVolume(const Mesh& mesh, const TetgenOptions& options) {
    const CleanSurface surface = cleanSurface(mesh, options.weld_tolerance);
    if (surface.faces.size() < 4) throw Error(Errc::Geometry, "the surface has fewer than four faces; TetGen needs a closed solid");

    const auto run = reinterpret_cast<TetgenAttemptFunction>(pluginSymbol(kTetgenModule, kTetgenEntry));
    TetgenVolume result;
    TetgenAttempt a = runTetgen(run, surface, "pYzQ", options.timeout_s);
    result.surface_preserved = a.status == 0;
    if (a.status != 0 && a.status != 3) {
        // "Y" could not recover the surface unchanged (or not in time): let TetGen
        // add Steiner points on the boundary.
        a = runTetgen(run, surface, "pzQ", options.timeout_s);
    }
    if (a.status == -1)
        throw Error(Errc::Geometry, "TetGen did not finish within " + std::to_string(static_cast<int>(options.timeout_s)) +
                                        " s; the cross-check cannot run on this surface");
    if (a.status != 0) {
        // note: Debian's libtet frees its mesh twice when it stops on a
        // self-intersection, so the child usually dies (status -2) instead of
        // reporting code 3. Either way TetGen's detector ("d") says whether the
        // surface intersects itself, and which faces.
        const TetgenAttempt d = runTetgen(run, surface, "pdzQ", options.timeout_s);
        if (d.status == 0 && d.intersecting > 0) {
            std::string message = "TetGen found a self-intersection: " + std::to_string(d.intersecting) +
                                  " intersecting triangles, among them";
            for (size_t i = 0; i < d.intersecting && i < 10; ++i) message += " " + std::to_string(d.named[i]);
            throw Error(Errc::Geometry, message + "; repair the self-intersections, or compute without --verify");
        }
        const std::string why = a.status == -2 ? std::string("TetGen failed") : whyRejected(a.status);
        throw Error(Errc::Geometry, why + "; the TetGen cross-check cannot run on this surface");
    }
    result.integrals = integralsFromMoments(a.moments);
    result.tetrahedra = a.tetrahedra;
    result.steiner_points = a.steiner_points;
    return result;
}

}  // namespace solidkit::verify
