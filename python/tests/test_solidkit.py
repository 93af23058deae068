"""The solidkit Python package against closed forms and independent tools
(trimesh's own mass integrals, Qhull through scipy for hulls, a brute-force
ray-triangle test in numpy), on arrays and on trimesh.Trimesh objects; its errors as
the exception classes of the CLI's exit codes; and the GIL released while the
core works. Run by scripts/test in its venv (PYTHONPATH=<build>/python)."""
import threading

import numpy as np
import pytest
import scipy.spatial
import trimesh

import solidkit


def test_box_mass_properties_in_closed_form():
    a, b, c = 1.0, 2.0, 3.0
    box = trimesh.creation.box(extents=(a, b, c))
    r = solidkit.massprops(box, density=2.0)
    m = 2.0 * a * b * c
    assert r["volume"] == pytest.approx(a * b * c, rel=1e-14)
    assert r["mass"] == pytest.approx(m, rel=1e-14)
    assert r["area"] == pytest.approx(2 * (a * b + b * c + a * c), rel=1e-14)
    expected = np.diag([m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b)])
    np.testing.assert_allclose(r["inertia"], expected, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(r["center_of_mass"], [0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(np.sort(r["principal_moments"]), np.sort(np.diag(expected)), rtol=1e-12)
    assert r["closed"] and r["consistently_oriented"] and r["outward"]
    # Mass instead of density: the same body, scaled.
    assert solidkit.massprops(box, mass=5.0)["density"] == pytest.approx(5.0 / 6.0, rel=1e-14)


def test_mass_properties_agree_with_trimesh():
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=1.3)
    sphere.apply_translation([0.3, -2.0, 1.0])
    r = solidkit.massprops(sphere.vertices, sphere.faces)
    assert r["volume"] == pytest.approx(sphere.volume, rel=1e-12)
    np.testing.assert_allclose(r["center_of_mass"], sphere.center_mass, rtol=1e-12, atol=1e-12)
    # trimesh's moment_inertia is about the centre of mass, for density 1.
    np.testing.assert_allclose(r["inertia"], sphere.moment_inertia, rtol=1e-10, atol=1e-12)
    # A trimesh.Trimesh gives what its arrays give.
    assert solidkit.massprops(sphere)["volume"] == r["volume"]


def test_hull_contains_every_point_and_has_qhulls_volume():
    rng = np.random.default_rng(7)
    points = rng.normal(size=(5000, 3))
    h = solidkit.hull(points)
    planes = h["face_planes"]
    assert h["points"] == 5000
    assert h["vertices"] == len(h["mesh"]["vertices"]) == len(h["vertex_sources"])
    np.testing.assert_array_equal(h["mesh"]["vertices"], points[h["vertex_sources"]])
    # Every input point on the inner side of every face plane (n·p + d <= 0), to the tolerance.
    assert np.max(points @ planes[:, :3].T + planes[:, 3]) <= h["tolerance"]
    qhull = scipy.spatial.ConvexHull(points)
    assert h["volume"] == pytest.approx(qhull.volume, rel=1e-10)
    assert sorted(qhull.vertices) == sorted(h["vertex_sources"])


def nearest_hits(vertices, faces, origins, directions):
    """Each ray's nearest t by Moller-Trumbore over every triangle, in numpy: inf for a miss."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    e1, e2 = b - a, c - a
    best = np.full(len(origins), np.inf)
    for i, (o, d) in enumerate(zip(origins, directions)):
        p = np.cross(d, e2)
        det = np.einsum("ij,ij->i", e1, p)
        with np.errstate(divide="ignore", invalid="ignore"):
            s = o - a
            u = np.einsum("ij,ij->i", s, p) / det
            q = np.cross(s, e1)
            v = (q @ d) / det
            t = np.einsum("ij,ij->i", e2, q) / det
        ok = (det != 0) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= 0)
        if ok.any():
            best[i] = t[ok].min()
    return best


def test_rays_agree_with_brute_force():
    mesh = trimesh.creation.icosphere(subdivisions=2)
    rng = np.random.default_rng(3)
    origins = rng.uniform(-2, 2, size=(1000, 3))
    directions = rng.normal(size=(1000, 3))
    r = solidkit.raycast(mesh, origins, directions)
    assert r["hit"].dtype == np.bool_
    expected = nearest_hits(np.asarray(mesh.vertices), np.asarray(mesh.faces), origins, directions)
    np.testing.assert_array_equal(r["hit"], np.isfinite(expected))
    assert r["hits"] == int(np.isfinite(expected).sum()) > 100
    np.testing.assert_allclose(r["t"][r["hit"]], expected[r["hit"]], rtol=1e-9)
    np.testing.assert_allclose(r["point"][r["hit"]], origins[r["hit"]] + directions[r["hit"]] * r["t"][r["hit"], None])
    misses = ~r["hit"]
    assert np.all(np.isinf(r["t"][misses])) and np.all(r["triangle"][misses] == -1)
    # Crossings: a ray from above down through the sphere's centre crosses it twice.
    down = np.tile([0, 0, -1.0], (50, 1))
    above = np.column_stack([rng.uniform(-0.5, 0.5, size=(50, 2)), np.full(50, 5.0)])
    count = solidkit.raycast(mesh.vertices, mesh.faces, above, down, query="count")["count"]
    assert set(count.tolist()) == {2}
    anyhit = solidkit.raycast(mesh, origins, directions, query="any")["hit"]
    np.testing.assert_array_equal(anyhit, r["hit"])


def test_inside_agrees_with_the_sphere_and_both_methods():
    sphere = trimesh.creation.icosphere(subdivisions=4, radius=1.0)
    rng = np.random.default_rng(5)
    points = rng.uniform(-1.5, 1.5, size=(4000, 3))
    r = np.linalg.norm(points, axis=1)
    clear = np.abs(r - 1) > 0.01  # the icosphere's chords are within 0.002 of the sphere
    for method in ("winding", "ray"):
        got = solidkit.inside(sphere, points, method=method)
        assert got["inside"].dtype == np.bool_
        np.testing.assert_array_equal(got["inside"][clear], (r < 1)[clear])
        assert not got["on_surface"][clear].any()
    # The winding number: far clusters by their expansion, within 0.05 (docs/inside.md, "Method").
    w = solidkit.inside(sphere.vertices, sphere.faces, points)["winding"]
    np.testing.assert_allclose(w[clear], (r < 1)[clear].astype(float), atol=0.05)
    # The corners are on the surface.
    assert solidkit.inside(sphere, sphere.vertices[:20])["on_surface"].all()
    # The ray test needs a closed surface; the winding number does not.
    with pytest.raises(solidkit.GeometryError):
        solidkit.inside(sphere.vertices, sphere.faces[1:], points, method="ray")
    assert len(solidkit.inside(sphere.vertices, sphere.faces[1:], points)["inside"]) == len(points)


def test_errors_carry_the_exit_code_classes():
    square = (np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float), np.array([[0, 1, 2], [0, 2, 3]]))
    with pytest.raises(solidkit.GeometryError) as e:
        solidkit.massprops(*square)
    assert e.value.exit_code == 4 and isinstance(e.value, solidkit.Error)
    # An open box (its top removed) is computed with allow_open, and warned about.
    box = trimesh.creation.box()
    top = np.flatnonzero(box.face_normals[:, 2] > 0.5)
    open_faces = np.delete(box.faces, top, axis=0)
    with pytest.raises(solidkit.GeometryError):
        solidkit.massprops(box.vertices, open_faces)
    assert solidkit.massprops(box.vertices, open_faces, allow_open=True)["warnings"]
    with pytest.raises(solidkit.InputError) as e:
        solidkit.massprops(np.array([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]]))
    assert e.value.exit_code == 3
    with pytest.raises(solidkit.InputError):
        solidkit.massprops(square[0], np.array([[0, 1, 7]]))
    with pytest.raises(solidkit.UsageError) as e:
        solidkit.hull(np.zeros((4, 2)))
    assert e.value.exit_code == 2
    with pytest.raises(solidkit.UsageError):
        solidkit.raycast(*square, np.zeros((2, 3)), np.ones((3, 3)))
    with pytest.raises(solidkit.UsageError):
        solidkit.massprops(*square, density=1.0, mass=1.0)
    with pytest.raises(solidkit.GeometryError):
        solidkit.hull(np.zeros((10, 3)))  # one point: no hull


def test_the_gil_is_released_while_rays_are_traced():
    mesh = trimesh.creation.icosphere(subdivisions=5)
    rng = np.random.default_rng(1)
    origins = rng.uniform(-2, 2, size=(400_000, 3))
    directions = rng.normal(size=(400_000, 3))
    done = threading.Event()
    worker = threading.Thread(target=lambda: (solidkit.raycast(mesh, origins, directions, threads=1), done.set()))
    ticks = 0
    worker.start()
    while not done.is_set():
        ticks += 1  # Python runs here only while the GIL is free
    worker.join()
    assert ticks > 1000
