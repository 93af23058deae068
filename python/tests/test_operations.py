"""simplify_hull, check, crop and decompose against closed forms and independent
tools (Qhull through scipy, trimesh's own volumes and slices), and every report
against the command's JSON for the same mesh: the fields, and their values
where the work is deterministic (the CLI is run when SOLIDKIT_BINARY names it,
as ctest does)."""
import json
import os
import subprocess

import numpy as np
import pytest
import scipy.spatial
import trimesh

import solidkit


def l_prism():
    """An L-shaped prism, closed and outward: the L (0,0)-(2,0)-(2,1)-(1,1)-(1,2)-(0,2), 1 high; volume 3."""
    outline = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], float)
    n = len(outline)
    vertices = np.vstack([np.c_[outline, np.zeros(n)], np.c_[outline, np.ones(n)]])
    faces = []
    for i, j, k in [(3, 4, 5), (3, 5, 0), (3, 0, 1), (3, 1, 2)]:  # a fan from the reflex corner, which sees all
        faces.append([n + i, n + j, n + k])  # top, counter-clockwise from above
        faces.append([k, j, i])              # bottom, reversed
    for i in range(n):
        j = (i + 1) % n
        faces += [[i, j, n + j], [i, n + j, n + i]]
    return vertices, np.array(faces)


def test_l_prism_is_a_solid_by_trimesh():
    v, f = l_prism()
    m = trimesh.Trimesh(v, f, process=False)
    assert m.is_watertight and m.is_winding_consistent and m.volume == pytest.approx(3.0, rel=1e-15)


def test_simplified_hull_keeps_its_budget_and_measures_its_error():
    rng = np.random.default_rng(3)
    points = rng.normal(size=(2000, 3))
    full = scipy.spatial.ConvexHull(points)
    r = solidkit.simplify_hull(points, max_vertices=16)
    corners = r["mesh"]["vertices"]
    assert r["mode"] == "inner" and r["vertices"] == len(corners) <= 16
    # Inner: every corner is an input point, the one vertex_sources names.
    np.testing.assert_array_equal(corners, points[r["vertex_sources"]])
    ours = scipy.spatial.ConvexHull(corners)
    assert r["volume"] == pytest.approx(ours.volume, rel=1e-10) and r["volume"] < full.volume
    assert r["full_hull"]["volume"] == pytest.approx(full.volume, rel=1e-10)
    # The error: the full hull's farthest corner outside the result is at
    # least as far as it is above any of the result's planes (Qhull's equations).
    above = np.max(points[full.vertices] @ ours.equations[:, :3].T + ours.equations[:, 3], axis=1)
    assert r["hausdorff"]["full_to_result"]["absolute"] >= above.max() - 1e-12
    # Outer, by planes: every input point inside what is returned.
    o = solidkit.simplify_hull(points, max_planes=20)
    assert o["mode"] == "outer" and o["planes"] <= 20
    outer = scipy.spatial.ConvexHull(o["mesh"]["vertices"])
    assert np.max(points @ outer.equations[:, :3].T + outer.equations[:, 3]) <= 1e-9
    with pytest.raises(solidkit.UsageError) as e:
        solidkit.simplify_hull(points, max_vertices=3)
    assert "max_vertices" in str(e.value) and "--" not in str(e.value)
    with pytest.raises(solidkit.UsageError):
        solidkit.simplify_hull(points)  # no budget


def test_check_finds_what_was_done_to_a_box():
    box = trimesh.creation.box()
    r = solidkit.check(box)
    assert r["passed"] and r["solid"] and r["components"]["count"] == 1
    # Two triangles (one face of the cube) removed: a square hole of 4 edges.
    top = np.flatnonzero(box.face_normals[:, 2] > 0.5)
    assert len(top) == 2
    holed = solidkit.check(box.vertices, np.delete(box.faces, top, axis=0))
    assert not holed["passed"] and holed["verdicts"]["closed"] is False
    assert holed["checks"]["boundary_edges"]["count"] == 4 and holed["checks"]["boundary_edges"]["holes"] == 1
    assert not trimesh.Trimesh(box.vertices, np.delete(box.faces, top, axis=0)).is_watertight
    # Every triangle reversed: closed and oriented, but inward (trimesh: negative volume).
    inward = solidkit.check(box.vertices, box.faces[:, ::-1], require="closed,oriented")
    assert inward["passed"] and inward["verdicts"]["outward"] is False
    assert trimesh.Trimesh(box.vertices, box.faces[:, ::-1], process=False).volume < 0
    # Two cubes overlapping by half: their faces cross.
    other = trimesh.creation.box()
    other.apply_translation([0.5, 0.25, 0.1])
    both = trimesh.util.concatenate([box, other])
    crossed = solidkit.check(both)
    assert crossed["checks"]["self_intersections"]["count"] > 0 and crossed["solid"] is False
    assert solidkit.check(both, self_intersections=False, require="closed")["solid"] is None
    with pytest.raises(solidkit.UsageError):
        solidkit.check(box, require="round")


def test_crop_of_a_sphere_agrees_with_trimesh_slice():
    sphere = trimesh.creation.icosphere(subdivisions=4, radius=1.0)
    r = solidkit.crop(sphere, planes=[[0, 0, 1, -0.3]], keep="both")  # keeps z <= 0.3 as "below"
    # trimesh's slice, without a cap (its caps need shapely): the cap is flat,
    # so about a point on its plane it adds nothing to the divergence-theorem
    # volume of the open part, which trimesh's triangles give alone.
    sliced = trimesh.intersections.slice_faces_plane(sphere.vertices, sphere.faces, plane_normal=[0, 0, -1],
                                                     plane_origin=[0, 0, 0.3])
    corners = sliced[0][sliced[1]] - [0, 0, 0.3]
    reference = np.sum(np.einsum("ij,ij->i", corners[:, 0], np.cross(corners[:, 1], corners[:, 2]))) / 6
    assert r["volume_kept"] == pytest.approx(reference, rel=1e-9)
    assert r["volume_kept"] + r["volume_removed"] == pytest.approx(sphere.volume, rel=1e-12)
    assert r["closed"] and r["watertight"] and not r["warnings"]
    # The kept piece as returned: its surface and its cap, closed, with the volume reported.
    m = r["mesh"]
    names = m["part_names"]
    kept = np.isin(m["triangle_parts"], [names.index("below"), names.index("below.cap")])
    piece = trimesh.Trimesh(m["vertices"], m["triangles"][kept])
    assert piece.is_watertight and piece.volume == pytest.approx(r["volume_kept"], rel=1e-12)
    cap = trimesh.Trimesh(m["vertices"], m["triangles"][m["triangle_parts"] == names.index("below.cap")])
    assert cap.area == pytest.approx(r["planes"][0]["cap_area"], rel=1e-12)


def test_crop_by_a_box_and_by_a_convex():
    box = trimesh.creation.box(extents=(2, 2, 2))
    r = solidkit.crop(box, box=[[-0.5, -1.5, -0.25], [0.5, 1.5, 0.75]])
    assert r["volume_kept"] == pytest.approx(1.0 * 2.0 * 1.0, rel=1e-14)
    # Subtracting a cube that takes a corner: 8 - 1 left, in closed pieces.
    corner = trimesh.creation.box(extents=(2, 2, 2))
    corner.apply_translation([1.5, 1.5, 1.5])  # overlaps [0.5, 1]^3
    s = solidkit.crop(box, subtract=corner)
    assert s["keep"] == "difference"
    assert sum(p["volume"] for p in s["pieces"]) == pytest.approx(8 - 0.125, rel=1e-13)
    assert all(p["closed"] for p in s["pieces"])
    with pytest.raises(solidkit.UsageError):
        solidkit.crop(box)
    with pytest.raises(solidkit.GeometryError):
        solidkit.crop(box, planes=[[0, 0, 1, 5]])  # keeps z <= -5: nothing


def test_decompose_splits_an_l_into_convex_hulls_that_cover_it():
    v, f = l_prism()
    r = solidkit.decompose(v, f, concavity=0.01)
    assert r["hull_count"] >= 2 and r["coverage"] >= 0.999
    assert r["input_volume"] == pytest.approx(3.0, rel=1e-14)
    total = 0.0
    for h in r["hulls"]:
        hull = trimesh.Trimesh(h["mesh"]["vertices"], h["mesh"]["triangles"])
        assert hull.is_watertight and hull.is_convex
        q = scipy.spatial.ConvexHull(h["mesh"]["vertices"])
        assert h["volume"] == pytest.approx(q.volume, rel=1e-10)
        total += q.volume
    assert total >= 3.0 * (1 - 1e-9)
    assert r["volume_outside"] == pytest.approx(total - 3.0, abs=1e-9)
    assert solidkit.decompose(v, f, max_hulls=1)["hull_count"] == 1
    with pytest.raises(solidkit.UsageError):
        solidkit.decompose(v, f, preset="ode")


# ---- the same report from the command line --------------------------------------

binary = os.environ.get("SOLIDKIT_BINARY", "")


def write_obj(path, vertices, faces):
    with open(path, "w") as out:
        for p in vertices:
            out.write("v %r %r %r\n" % tuple(float(x) for x in p))  # shortest round-trip: the same doubles read back
        for t in faces:
            out.write("f %d %d %d\n" % tuple(int(i) + 1 for i in t))


def cli(*args):
    run = subprocess.run([binary, *args], capture_output=True, text=True)
    assert run.returncode in (0, 1), run.stderr
    return json.loads(run.stdout)


def same(python, command, path=""):
    """Every field of the Python result is the command's, with the same value (arrays as lists)."""
    if isinstance(python, dict):
        for key, value in python.items():
            assert key in command, f"{path}.{key} is not in the command's report"
            same(value, command[key], f"{path}.{key}")
    elif isinstance(python, np.ndarray):
        np.testing.assert_array_equal(python, np.array(command, dtype=python.dtype), err_msg=path)
    elif isinstance(python, list):
        assert len(python) == len(command), path
        for i, (a, b) in enumerate(zip(python, command)):
            same(a, b, f"{path}[{i}]")
    else:
        assert python == command, f"{path}: {python!r} against {command!r}"


@pytest.mark.skipif(not binary, reason="SOLIDKIT_BINARY does not name the solidkit executable (ctest sets it)")
def test_reports_are_the_commands(tmp_path):
    v, f = l_prism()
    obj = str(tmp_path / "l.obj")
    write_obj(obj, v, f)
    same(solidkit.check(v, f), cli("check", obj))
    same(solidkit.massprops(v, f), cli("massprops", obj))
    h = solidkit.hull(v)
    del h["mesh"]
    same(h, cli("hull", obj, "--json"))
    s = solidkit.simplify_hull(v, max_vertices=6)
    del s["mesh"]
    same(s, cli("simplify-hull", obj, "-o", str(tmp_path / "s.obj"), "--max-vertices", "6", "--json"))
    c = solidkit.crop(v, f, planes=[[1, 0, 0, -0.5]], keep="both")
    del c["mesh"]
    same(c, cli("crop", obj, "--plane", "1,0,0,-0.5", "--keep", "both", "--json"))
    d = solidkit.decompose(v, f, concavity=0.01)
    command = cli("decompose", obj, "--concavity", "0.01", "--json")
    for hull in d["hulls"]:
        del hull["mesh"]
    del d["seconds"], command["seconds"], d["preprocess"]["seconds"], command["preprocess"]["seconds"]
    same(d, command)


def test_bad_arguments_are_usage_errors():
    box = trimesh.creation.box()
    calls = [
        lambda: solidkit.crop(box, planes=[[0, 0, 1]]),               # three numbers a plane
        lambda: solidkit.crop(box, planes=[[0, 0, 0, 1]]),            # a zero normal
        lambda: solidkit.crop(box, box=[[1, 1, 1], [0, 0, 0]]),       # low above high
        lambda: solidkit.crop(box, planes=[0, 0, 1, 0], keep="sideways"),
        lambda: solidkit.crop(box, planes=[0, 0, 1, 0], quantize=9),
        lambda: solidkit.simplify_hull(box, max_vertices=-1),
        lambda: solidkit.simplify_hull(box, max_vertices=8, mode="middle"),
        lambda: solidkit.decompose(box, max_hulls=-2),
        lambda: solidkit.decompose(box, preprocess="maybe"),
        lambda: solidkit.check(box, max_examples=-1),
        lambda: solidkit.check(box, require="closed", threads=1.5),
        lambda: solidkit.massprops(box, density=-1.0),
        lambda: solidkit.massprops(box, weld_tolerance=-1e-9),
        lambda: solidkit.check(box, weld_tolerance=2.0),
        lambda: solidkit.hull(box, tolerance=0.5),
    ]
    for i, call in enumerate(calls):
        with pytest.raises(solidkit.UsageError) as e:
            call()
        assert e.value.exit_code == 2, i
    # One plane may be given as its four numbers.
    assert solidkit.crop(box, planes=[0, 0, 1, 0])["volume_kept"] == pytest.approx(0.5, rel=1e-15)
