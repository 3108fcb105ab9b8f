"""Chunked noise maps: the Dask result equals the in-process one, chunks bound the task size."""

import numpy as np
import pytest

from propnoise.studies import noise_map as nm
from propnoise.studies.toy import straight_flyover_levels

pytest.importorskip("distributed")

SOURCE = {"height_m": 300.0, "speed_m_s": 77.2, "lw_db": 130.0,
          "x_m": np.linspace(-3000.0, 3000.0, 401)}


def test_ground_grid_and_chunks():
    obs = nm.ground_grid([0.0, 10.0, 20.0], [-5.0, 5.0], z=1.2)
    assert obs.shape == (6, 3)
    assert np.allclose(obs[:3, 0], [0, 10, 20]) and np.allclose(obs[:, 2], 1.2)
    slices = nm.chunk_slices(10, 4)
    assert [(s.start, s.stop) for s in slices] == [(0, 4), (4, 8), (8, 10)]
    with pytest.raises(ValueError, match="chunk_size"):
        nm.chunk_slices(10, 0)


def test_dask_map_equals_single_process_and_closed_form(client):
    obs = nm.ground_grid(np.linspace(-500, 500, 21), np.linspace(-400, 400, 17))
    serial = nm.noise_map(straight_flyover_levels, SOURCE, obs, chunk_size=50, progress=False)
    dist = nm.noise_map(straight_flyover_levels, SOURCE, obs, chunk_size=50, client=client,
                        progress=False)
    for name in ("lmax", "sel"):
        np.testing.assert_array_equal(dist[name], serial[name])
    # Closed forms under the track's middle: Lmax = Lw - 10 log10(4 pi h^2) at the closest
    # point; SEL of a source passing at speed V at closest distance d over x in [-L, L]: the
    # integral of 1/(d^2 + V^2 t^2) over |t| <= L/V is 2 atan(L/d)/(V d), so
    # SEL = Lw - 10 log10(4 pi) + 10 log10(2 atan(L/d)/(V d)).
    i = np.argmin(np.hypot(obs[:, 0], obs[:, 1]))
    d = SOURCE["height_m"] - obs[i, 2]
    assert dist["lmax"][i] == pytest.approx(130.0 - 10 * np.log10(4 * np.pi * d**2), abs=1e-9)
    integral = 2 * np.arctan(3000.0 / d) / (SOURCE["speed_m_s"] * d)
    sel = 130.0 - 10 * np.log10(4 * np.pi) + 10 * np.log10(integral)
    assert dist["sel"][i] == pytest.approx(sel, abs=0.005)  # trapezoid over 15 m node spacing


def test_every_task_sees_at_most_one_chunk():
    sizes = []

    def record_size(source, observers):
        sizes.append(len(observers))
        return {"n": np.full(len(observers), float(len(observers)))}

    obs = nm.ground_grid(np.arange(7.0), np.arange(5.0))
    out = nm.noise_map(record_size, None, obs, chunk_size=8, progress=False)
    assert max(sizes) == 8 and sum(sizes) == 35
    assert out["n"].shape == (35,)


def test_bad_observers_and_bad_results_are_rejected():
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        nm.noise_map(straight_flyover_levels, SOURCE, np.zeros((4, 2)), progress=False)
    with pytest.raises(ValueError, match="first axis"):
        nm.noise_map(lambda s, o: {"x": np.zeros(len(o) + 1)}, None, np.zeros((4, 3)),
                     progress=False)


def test_flyover_map_in_chunks_equals_one_evaluation_of_all_observers(client):
    """The flyover model evaluated chunk by chunk on 2 workers equals one evaluation of the
    whole set of observers (chunking is exact, not an approximation)."""
    pytest.importorskip("propnoise.flyover")
    from propnoise.cases import x57
    from propnoise.studies.flyover_map import flyover_chunk, level_flight_source

    start = x57.initial_design(7)
    airfoil, area = x57.analytic_mh117_fit()
    source = level_flight_source({"chord_m": start["chord"], "theta_rad": start["theta"]},
                                 num_nodes=9, num_times=16, half_length_m=800.0,
                                 airfoil=airfoil, area_coefficient=area)
    obs = nm.ground_grid(np.linspace(-300, 300, 4), np.linspace(-200, 200, 3))
    whole = flyover_chunk(source, obs)
    chunked = nm.noise_map(flyover_chunk, source, obs, chunk_size=5, client=client,
                           progress=False)
    for name in ("lamax", "sel"):
        np.testing.assert_allclose(chunked[name], whole[name], rtol=0, atol=1e-9)
    # symmetric observers either side of the track hear the same level to within the
    # rotation's small asymmetry, and the track is loudest
    sel = chunked["sel"].reshape(3, 4)
    assert np.all(sel[1] > sel[0]) and np.all(sel[1] > sel[2])
