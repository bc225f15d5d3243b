"""The Python package against the library's own reference values (SPEC §3) and properties:
exact energies, bounds that hold, gradients against finite differences, regular
triangulations, stars, files, and errors as exceptions."""

from fractions import Fraction

import numpy as np
import pytest

import hotmesh

RIGHT = (np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[0, 1, 2]]))


def test_right_triangle_reference_values_exactly():
    m = hotmesh.Mesh(*RIGHT)
    # SPEC §3: the right triangle's formula energies are 1/12, 1/6, 1/12.
    for star, expected in [(0, Fraction(1, 12)), (1, Fraction(1, 6)), (2, Fraction(1, 12))]:
        e = m.energy(star=star, precision="exact")
        assert e.exact == expected
        # The float is the correctly rounded value, and the bound is that rounding's distance.
        assert e.value == float(expected)
        assert abs(Fraction(e.value) - expected) <= Fraction(e.error_bound) <= Fraction(e.value) * 2**-52


def test_f64_value_is_within_its_bound_of_exact():
    m = hotmesh.generate("square", 300, seed=3, jitter=0.2)
    for star in (0, 1, 2):
        f = m.energy(star=star)
        x = m.energy(star=star, precision="exact").exact
        assert abs(Fraction(f.value) - x) <= Fraction(f.error_bound)
        assert f.precision == "f64"


def test_per_triangle_parts_sum_to_the_total():
    m = hotmesh.generate("disk", 200, seed=1)
    e = m.energy(per_triangle=True)
    assert e.per_triangle.shape == (m.n_triangles,)
    assert abs(e.per_triangle.sum() - e.value) <= e.error_bound + e.per_triangle_bound.sum()


def test_gradient_matches_central_differences():
    m = hotmesh.generate("square", 150, seed=2, jitter=0.3)
    value, dx, dw = m.gradient(method="analytic")
    v2, dx_exact, dw_exact = m.gradient(method="exact")
    assert dx.shape == (m.n_vertices, 2) and dw.shape == (m.n_vertices,)
    assert np.allclose(dx, dx_exact, rtol=1e-9, atol=1e-12)
    # One coordinate by central differences.
    p, t, w = m.points, m.triangles, m.weights
    v = next(i for i in range(m.n_vertices) if abs(dx[i, 0]) > 1e-6)
    h = 1e-6
    p1, p2 = p.copy(), p.copy()
    p1[v, 0] += h
    p2[v, 0] -= h
    fd = (hotmesh.Mesh(p1, t, w).energy().value - hotmesh.Mesh(p2, t, w).energy().value) / (2 * h)
    assert abs(fd - dx[v, 0]) <= 1e-5 * max(1.0, abs(dx[v, 0]))


def test_regular_triangulation_hides_heavy_points_and_checks():
    rng = np.random.default_rng(5)
    pts = rng.random((200, 2))
    w = np.zeros(200)
    w[0] = -1.0  # far below: hidden
    m, hidden = hotmesh.regular(pts, w)
    assert 0 in hidden
    report = m.check()
    assert report["regular"] is True


def test_stars_tile_the_area():
    m = hotmesh.generate("square", 400, seed=4)
    s0, s1, s2, edges = m.stars()
    assert s0.shape == (m.n_vertices,) and s1.shape == (len(edges),) and s2.shape == (m.n_triangles,)
    assert abs(s0.sum() - 1.0) < 1e-12


def test_save_and_load_keep_the_mesh(tmp_path):
    m = hotmesh.generate("lshape", 150, seed=6)
    path = tmp_path / "m.json"
    m.save(path)
    back = hotmesh.load(path)
    assert np.array_equal(back.points, m.points) and np.array_equal(back.triangles, m.triangles)


def test_errors_are_value_errors_with_the_librarys_message(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"points": [[0, 0], [1, 0]], "triangles": [[0, 1, 2]]}')
    with pytest.raises(ValueError, match="bad.json"):
        hotmesh.load(bad)
    with pytest.raises(ValueError, match="vertex 7"):
        hotmesh.Mesh(RIGHT[0], np.array([[0, 1, 7]]))
    with pytest.raises(ValueError, match="unknown family"):
        hotmesh.Mesh(*RIGHT).energy(family="nope")
    with pytest.raises(ValueError, match="mpfr:8"):
        hotmesh.Mesh(*RIGHT).energy(precision="mpfr:8")
    # A value f64 cannot vouch for is refused, not returned; auto and exact deliver it.
    tiny = hotmesh.Mesh(RIGHT[0] * 1e-160, RIGHT[1])
    with pytest.raises(ValueError, match="rerun"):
        tiny.energy()
    assert tiny.energy(precision="exact").exact == Fraction(1, 6) * Fraction(1e-160) ** 4


def test_meshio_round_trip_keeps_points_triangles_and_weights(tmp_path):
    meshio = pytest.importorskip("meshio")
    m = hotmesh.generate("disk", 120, seed=7)
    w = np.linspace(0.0, 1e-3, m.n_vertices)
    m = hotmesh.Mesh(m.points, m.triangles, w)
    e = m.energy(per_triangle=True)
    mm = hotmesh.to_meshio(m, cell_data={"energy": e.per_triangle})
    path = tmp_path / "m.vtu"
    mm.write(path)
    back = hotmesh.Mesh.from_meshio(meshio.read(path))
    assert np.array_equal(hotmesh.from_meshio(m.to_meshio()).points, m.points)
    assert np.array_equal(back.points, m.points) and np.array_equal(back.triangles, m.triangles)
    assert np.array_equal(back.weights, m.weights)
    assert back.energy().value == e.value
    with pytest.raises(ValueError, match="no triangle"):
        hotmesh.from_meshio(meshio.Mesh(np.zeros((2, 3)), [("line", np.array([[0, 1]]))]))


def test_optimize_lowers_the_energy_and_reports_every_iteration():
    m = hotmesh.generate("square", 300, seed=8, jitter=0.3)
    rows = []
    out, summary = m.optimize(method="nsh", iters=5, callback=rows.append)
    assert summary["final_energy"] < summary["initial_energy"]
    assert len(rows) == summary["iterations"] > 0 and "energy" in rows[0]
    assert out.n_vertices == m.n_vertices
    assert np.array_equal(out.weights, m.weights)  # nsh moves positions only by default
    assert out.check()["constrained_regular"] is True


def test_optimize_keeps_the_sizing_it_is_given():
    m = hotmesh.generate("square", 300, seed=8, jitter=0.3)
    # Uniform sizing is the classical Lloyd; the input's spacing and an explicit one equal to a
    # constant give other (density-weighted) targets.
    uniform, _ = m.optimize(method="lloyd", iters=5, sizing="uniform")
    default, _ = m.optimize(method="lloyd", iters=5)
    graded, _ = m.optimize(method="lloyd", iters=5, sizing=0.02 + 0.2 * m.points[:, 0])
    assert not np.array_equal(uniform.points, default.points)
    assert not np.array_equal(uniform.points, graded.points)
    # Grading towards x = 0 pulls vertices there: more of them left of the middle.
    assert (graded.points[:, 0] < 0.5).sum() > (uniform.points[:, 0] < 0.5).sum()
    with pytest.raises(ValueError, match="sizing"):
        m.optimize(method="lloyd", iters=2, sizing=np.ones(3))
    with pytest.raises(ValueError, match="positive"):
        m.optimize(method="lloyd", iters=2, sizing=np.zeros(m.n_vertices))
    with pytest.raises(ValueError, match="unknown sizing"):
        m.optimize(method="lloyd", iters=2, sizing="coarse")


def test_log_every_changes_only_the_rows_the_callback_sees():
    m = hotmesh.generate("square", 300, seed=8, jitter=0.3)
    quiet, s_quiet = m.optimize(method="lloyd", iters=10, sizing="uniform")
    every, sparse = [], []
    _, s_every = m.optimize(method="lloyd", iters=10, sizing="uniform", callback=every.append)
    out, s_sparse = m.optimize(method="lloyd", iters=10, sizing="uniform", callback=sparse.append, log_every=4)
    # The mesh is the same bits however often the run is measured.
    assert np.array_equal(out.points, quiet.points) and np.array_equal(out.triangles, quiet.triangles)
    assert [r["iter"] for r in sparse] == [3, 7, 9]
    drop = lambda r: {k: v for k, v in r.items() if k != "wall_s"}  # noqa: E731
    assert [drop(r) for r in sparse] == [drop(every[i]) for i in (3, 7, 9)]
    assert s_quiet["iterations"] == s_every["iterations"] == s_sparse["iterations"] == len(every) == 10
    with pytest.raises(ValueError, match="log_every"):
        m.optimize(method="lloyd", iters=2, log_every=0)


def test_a_step_limit_holds_the_smoother_back():
    m = hotmesh.generate("square", 300, seed=8, jitter=0.3)
    free, _ = m.optimize(method="lloyd", iters=1, sizing="uniform")
    held, _ = m.optimize(method="lloyd", iters=1, sizing="uniform", step_limit="half-inradius")
    step = lambda out: np.linalg.norm(out.points - m.points, axis=1)  # noqa: E731
    assert step(held).max() < step(free).max() and np.all(step(held) <= step(free) * (1 + 1e-12))
    with pytest.raises(ValueError, match="unknown step limit"):
        m.optimize(method="lloyd", iters=1, step_limit="tiny")


def test_a_callback_exception_stops_the_run_and_propagates():
    m = hotmesh.generate("square", 300, seed=8, jitter=0.3)
    seen = []

    def stop_after_two(row):
        seen.append(row)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        m.optimize(method="lloyd", iters=50, callback=stop_after_two)
    assert len(seen) == 2


def test_ctrl_c_interrupts_an_optimization_between_iterations():
    import os
    import signal
    import threading
    import time

    m = hotmesh.generate("square", 3000, seed=9, jitter=0.3)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            m.optimize(method="lloyd", iters=100000)
    finally:
        timer.cancel()
    # Stopped at the next iteration, not after 100000 of them.
    assert time.monotonic() - start < 30


def test_hessian_is_symmetric_and_agrees_with_hvp():
    pytest.importorskip("scipy")
    m = hotmesh.generate("square", 120, seed=10, jitter=0.3)
    h = m.hessian()
    n = m.n_vertices
    assert h.shape == (3 * n, 3 * n)
    assert abs(h - h.T).max() <= 1e-9 * abs(h).max()
    rng = np.random.default_rng(1)
    v = rng.standard_normal(3 * n)
    assert np.allclose(h @ v, m.hvp(v), rtol=1e-10, atol=1e-10 * abs(h).max())
    with pytest.raises(ValueError, match="needs"):
        m.hvp(v[:5])


def test_laplacian_is_symmetric_with_zero_row_sums():
    pytest.importorskip("scipy")
    m = hotmesh.generate("disk", 200, seed=11)
    lap = m.laplacian()
    assert lap.shape == (m.n_vertices, m.n_vertices)
    assert abs(lap - lap.T).max() == 0.0
    assert np.allclose(lap @ np.ones(m.n_vertices), 0.0, atol=1e-12)


def test_bad_arrays_are_refused_clearly_and_layouts_do_not_matter():
    p, t = RIGHT
    with pytest.raises(ValueError, match="shape"):
        hotmesh.Mesh(p[:, :1], t)
    with pytest.raises(ValueError, match="shape"):
        hotmesh.Mesh(p, t[:, :2])
    with pytest.raises(TypeError, match="numeric"):
        hotmesh.Mesh(np.array([["a", "b"]] * 3), t)
    with pytest.raises(TypeError, match="integer vertex indices"):
        hotmesh.Mesh(p, t + 0.5)
    with pytest.raises(ValueError, match="not in 0..3"):
        hotmesh.Mesh(p, np.array([[0, 1, -1]]))
    with pytest.raises(ValueError):
        hotmesh.Mesh(np.array([[0.0, 0.0], [1.0, np.nan], [0.0, 1.0]]), t)
    with pytest.raises(ValueError, match="weights for"):
        hotmesh.Mesh(p, t, np.zeros(2))
    # Lossless conversions are made: integer points, integral float indices.
    a = hotmesh.Mesh(np.array([[0, 0], [1, 0], [0, 1]]), t.astype(np.float64))
    assert a.energy(precision="exact").exact == Fraction(1, 6)
    # Fortran order and strided views give the same mesh as C order.
    m = hotmesh.generate("square", 200, seed=12, jitter=0.2)
    pts, tris = m.points, m.triangles
    wide = np.zeros((len(pts), 4))
    wide[:, ::2] = pts
    for q, s in [(np.asfortranarray(pts), np.asfortranarray(tris)), (wide[:, ::2], tris[::1])]:
        assert not (q.flags.c_contiguous and s.flags.c_contiguous) or q is pts
        same = hotmesh.Mesh(q, s)
        assert same.energy().value == m.energy().value


def test_results_are_deterministic():
    m = hotmesh.generate("disk", 400, seed=13, jitter=0.3)
    a, b = m.gradient(), m.gradient()
    assert a[0] == b[0] and np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2])
    o1, _ = m.optimize(iters=3)
    o2, _ = m.optimize(iters=3)
    assert np.array_equal(o1.points, o2.points) and np.array_equal(o1.triangles, o2.triangles)


def test_the_gil_is_released_during_a_long_optimization():
    import threading

    m = hotmesh.generate("square", 3000, seed=14, jitter=0.3)
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.01)

    import time

    t = threading.Thread(target=count)
    t.start()
    try:
        start = time.perf_counter()
        m.optimize(method="lloyd", iters=200)
        elapsed = time.perf_counter() - start
    finally:
        done.set()
        t.join()
    # The counter ran while the optimization held no GIL (about 100 ticks a second). With the
    # GIL held it would tick about once, before the call and after it; the bound is relative
    # to the call's own time, which a faster machine or a faster Lloyd shrinks (40 iterations
    # once took 40 ms, 4 ticks, and failed a fixed threshold of 5).
    assert len(ticks) >= max(3, 0.3 * elapsed / 0.01), (len(ticks), elapsed)


def test_poisson_recovers_a_linear_solution_exactly_up_to_rounding():
    # DEC's Laplacian is exact for linear functions at interior vertices (each closed dual cell
    # gives sum over edges of ⋆1 (x_j − x_i) = 0, whatever the signs of ⋆1): with f = 0 and
    # g = x + 2y on the boundary, u = x + 2y at every vertex.
    m = hotmesh.generate("disk", 400, seed=15, jitter=0.2)
    p = m.points
    exact = p[:, 0] + 2 * p[:, 1]
    u, info = m.poisson(np.zeros(m.n_vertices), exact)
    assert info["residual"] < 1e-10 and isinstance(info["nonpositive_star1"], int)
    assert np.max(np.abs(u - exact)) < 1e-10
    # The rigorous bound on the distance to the exact DEC solution (here x + 2y itself, up to
    # the rounding of `exact`) covers the computed error.
    assert info["bound"] is not None and info["unvouched"] is None
    assert np.max(np.abs(u - exact)) <= info["bound"] + 4e-16 * np.max(np.abs(exact))
    with pytest.raises(ValueError, match="one value per vertex"):
        m.poisson(np.zeros(3), exact)


def _smallest_angle_deg(m):
    p = m.points[m.triangles]
    smallest = 180.0
    for k in range(3):
        a, b, c = p[:, k], p[:, (k + 1) % 3], p[:, (k + 2) % 3]
        u, v = b - a, c - a
        cos = (u * v).sum(1) / np.linalg.norm(u, axis=1) / np.linalg.norm(v, axis=1)
        smallest = min(smallest, np.degrees(np.arccos(np.clip(cos, -1, 1))).min())
    return smallest


def test_optimize_min_angle_is_a_floor_nsh_never_goes_below():
    m = hotmesh.generate("disk", 150, seed=5)
    # The result's smallest angle is at least min(floor, the input's): here the input's.
    floor = _smallest_angle_deg(m)
    out, _ = m.optimize(method="nsh", iters=10, smooth_iters=20, min_angle=floor)
    # numpy's angles are not the library's rigorous ones: a rounding's worth of slack.
    assert _smallest_angle_deg(out) >= floor - 1e-9
    with pytest.raises(ValueError, match="nsh and dec-error"):
        m.optimize(method="hot", iters=2, min_angle=20.0)
