"""Calibration on several recordings and the run-time baseline (issue 15): what makes a recognizer
transfer to kitchens it was not calibrated in."""

import json

import numpy as np
import pytest
import yaml

from conftest import exact_spec
from cookbot.errors import CookbotError
from cookbot.perception.calibration import calibrate, evaluate
from cookbot.perception.curves import (
    EDGE_TOLERANCE, CalibrationCurves, SimilarityCurves, anchored_bounds, baseline_follow, moving_average,
    window_starts,
)
from cookbot.perception.optimize import GASettings
from cookbot.perception.recognizer import Baseline, Recognizer, RecognizerSpec, load_recognizer
from cookbot.perception.sigmoid import fit_sigmoids
from cookbot.perception.similarity import SimilarityData, save_similarities
from cookbot.perception.synthetic import synthetic_similarities

QUICK = GASettings(population=30, generations=8)


def kitchen(gains: tuple[float, float], seed: int, offset: float = 0.0, n_frames: int = 600) -> SimilarityData:
    """Two prompts saying the change happened, each rising by its gain at the water-boiling-shaped change
    (60 s at 10 fps, ending at 54 s), over its own level plus ``offset`` (a kitchen's light)."""
    rng = np.random.default_rng(seed)
    x = np.arange(n_frames) / (n_frames - 1)
    state = np.clip((x - 0.5) / 0.4, 0, 1) ** 2 * (3 - 2 * np.clip((x - 0.5) / 0.4, 0, 1))
    similarities = 0.2 + offset + np.outer(state, gains) + rng.normal(0, 0.002, (n_frames, 2))
    return SimilarityData.at_fps(similarities, np.array([1.0, 1.0]), 10.0, prompts=("steam", "bubbles"),
                                 t_data=0.9 * (n_frames - 1) / 10.0)


def test_one_recording_without_a_baseline_is_the_papers_curves(boiling):
    weights = np.random.default_rng(0).random((6, boiling.n_prompts))
    paper, ours = SimilarityCurves(boiling).evaluate(weights), CalibrationCurves([boiling]).evaluate(weights)
    (only,) = ours.recordings
    assert np.array_equal(only.scaled, paper.scaled) and np.array_equal(ours.score, paper.score)
    assert np.array_equal(ours.a_min, paper.low) and np.array_equal(ours.a_max, paper.high)
    alone, listed = calibrate(boiling, settings=QUICK), calibrate([boiling], settings=QUICK)
    assert alone.weights.tolist() == listed.weights.tolist() and (alone.a_min, alone.a_max) == (listed.a_min, listed.a_max)
    assert alone.calibration.recordings is None and alone.baseline is None


def test_recordings_share_the_mean_of_their_minima_and_maxima_and_score_their_worst_E():
    recordings = [kitchen((0.05, 0.03), 1), kitchen((0.02, 0.03), 2, offset=0.01)]
    weights = np.array([[1.0, 0.0], [0.0, 1.0], [0.5, 0.5]])
    result = CalibrationCurves(recordings).evaluate(weights)
    averaged = [SimilarityCurves(data).averaged(weights) for data in recordings]
    a_min = np.mean([m.min(axis=1) for m in averaged], axis=0)
    a_max = np.mean([m.max(axis=1) for m in averaged], axis=0)
    assert result.a_min == pytest.approx(a_min) and result.a_max == pytest.approx(a_max)
    for m, evaluation, score in zip(averaged, result.recordings, result.scores):
        scaled = (m - a_min[:, None]) / (a_max - a_min)[:, None]
        assert evaluation.scaled == pytest.approx(scaled)
        assert score == pytest.approx(fit_sigmoids(scaled).score(0.8))
    assert result.score.tolist() == result.scores.min(axis=0).tolist()
    assert (result.scores[0] != result.scores[1]).all()  # the worst is a choice between different values


def test_a_prompt_that_holds_in_one_kitchen_only_is_not_chosen_on_several():
    """'steam' rises most in the first kitchen but little in the second; 'bubbles' the same in both.
    Calibrated on the first alone, ONE takes steam and misses in a kitchen like the second; on both,
    it takes bubbles, which fires there when it does in the second."""
    first, second, later = kitchen((0.05, 0.03), 1), kitchen((0.015, 0.03), 2), kitchen((0.015, 0.03), 3)
    alone = calibrate(first, "one", source="first.npz")
    both = calibrate([first, second], "one", source=["first.npz", "second.npz"])
    assert [p.text for p in alone.prompts if p.weight] == ["steam"]
    assert [p.text for p in both.prompts if p.weight] == ["bubbles"]
    assert evaluate(alone, later).t_detected is None
    assert evaluate(both, later).t_detected == pytest.approx(evaluate(both, second).t_detected, abs=1.0)
    assert both.calibration.source == min(both.calibration.recordings, key=lambda r: r.E).source
    assert [(r.source, r.frames) for r in both.calibration.recordings] == [("first.npz", 600), ("second.npz", 600)]


def test_a_baseline_re_anchors_a_dimmer_kitchen():
    """The same change seen 0.01 lower everywhere (a dimmer kitchen): the paper's fixed scaling never
    reaches 0.8; re-anchored on the first 10 s, the recognizer fires when it does in the bright one."""
    bright, dim = kitchen((0.03, 0.03), 1), kitchen((0.03, 0.03), 1, offset=-0.01)
    fixed = calibrate(bright, "all")
    anchored = calibrate(bright, "all", baseline_seconds=10.0)
    assert anchored.baseline.follow == 1.0  # one recording cannot say: the whole scaling moves
    assert evaluate(fixed, dim).t_detected is None
    assert evaluate(anchored, dim).t_detected == pytest.approx(evaluate(fixed, bright).t_detected)
    assert evaluate(anchored, bright).t_detected == evaluate(fixed, bright).t_detected


def test_the_baseline_follows_the_changed_level_as_far_as_the_recordings_say():
    """Kitchens that start at different levels but end at the same one (more or less butter): a_max does
    not follow the baseline (follow near 0), so a kitchen that starts higher still fires when the others
    do. The fixed scaling fires early there, and a baseline that moves a_max too (one recording's) never."""
    recordings = [kitchen((0.03 - d, 0.03 - d), seed, offset=d) for seed, d in ((1, 0.0), (2, 0.006), (3, 0.012))]
    spec = calibrate(recordings, "all", baseline_seconds=10.0)
    assert spec.baseline.follow == pytest.approx(0.0, abs=0.05)
    starts_high = kitchen((0.01, 0.01), 4, offset=0.02)
    usual = evaluate(spec, recordings[0]).t_detected
    assert evaluate(spec, starts_high).t_detected == pytest.approx(usual, abs=1.0)
    assert evaluate(calibrate(recordings, "all"), starts_high).t_detected < usual - 3.0
    moving = calibrate(recordings[0], "all", baseline_seconds=10.0)
    assert moving.baseline.follow == 1.0 and evaluate(moving, starts_high).t_detected is None


def test_baseline_follow_is_the_slope_of_the_maxima_on_the_shifts_kept_in_0_1():
    shifts = np.array([[-1.0], [0.0], [1.0]])
    assert baseline_follow(shifts, 2.0 + 0.5 * shifts).tolist() == [0.5]
    assert baseline_follow(shifts, 2.0 + 3.0 * shifts).tolist() == [1.0]
    assert baseline_follow(shifts, 2.0 - 0.5 * shifts).tolist() == [0.0]
    assert baseline_follow(np.zeros((1, 1)), np.ones((1, 1))).tolist() == [1.0]


def test_anchored_bounds_move_low_by_the_shift_and_high_by_follow_times_it():
    assert anchored_bounds(1.0, 3.0, 0.5, 1.0) == (1.5, 3.5)
    assert anchored_bounds(1.0, 3.0, 0.5, 0.0) == (1.5, 3.0)
    assert anchored_bounds(1.0, 3.0, -0.5, 0.5) == (0.5, 2.75)
    low, high = anchored_bounds(1.0, 3.0, 10.0, 0.0)  # a start far above the calibrated end
    assert (low, high - low) == (11.0, 0.5)  # a quarter of the calibrated range is left to climb


def baseline_spec(seconds: float = 5.0, level: float = 0.0, fps: float | None = 1.0, follow: float = 1.0):
    return exact_spec(fps=fps).model_copy(update={"baseline": Baseline(seconds=seconds, level=level, follow=follow)})


def test_a_recognizer_does_not_fire_during_its_baseline():
    """Averages at the threshold from the first frame: the state is taken as unchanged for the first 5 s,
    so the recognizer fires at the first frame after them (anchored on a level equal to the calibration's)."""
    spec = baseline_spec(level=0.9)
    recognizer = Recognizer(spec)
    readings = [recognizer.update_similarities(np.array([0.9]), float(t)) for t in range(8)]
    assert [r.done for r in readings] == [False] * 5 + [True] * 3
    assert all(r.average == pytest.approx(0.9) for r in readings)
    data = SimilarityData.at_fps(np.full((8, 1), 0.9), np.array([1.0]), fps=1.0)
    assert Recognizer(spec).replay(data)[2].tolist() == [r.done for r in readings]


def test_a_baseline_shorter_than_a_frame_holds_the_first_frame_online_as_offline():
    """However short the baseline (any seconds > 0 is valid), its first frame is in it, online as
    offline: that frame sets the shift and the recognizer cannot fire on it."""
    spec = baseline_spec(seconds=1e-12, level=0.9)
    data = SimilarityData.at_fps(np.full((4, 1), 0.9), np.array([1.0]), fps=1.0)
    values, averages, done = Recognizer(spec).replay(data)
    online = Recognizer(spec)
    readings = [online.update_similarities(row, t) for row, t in zip(data.similarities, data.timestamps)]
    assert [r.done for r in readings] == done.tolist() == [False, True, True, True]
    assert [r.average for r in readings] == averages.tolist() and averages == pytest.approx(0.9)


def test_a_frame_at_the_baseline_s_end_is_after_it_online_as_offline():
    """The baseline is ``[t0, t0 + seconds)``, its end blurred by EDGE_TOLERANCE as `baseline_frames`
    has it: a frame at ``t0 + seconds - EDGE_TOLERANCE`` is past the baseline, and may fire."""
    spec = baseline_spec(seconds=1.0, level=0.9, fps=None)
    stamps = np.array([0.0, 1.0 - EDGE_TOLERANCE, 2.0])
    data = SimilarityData(np.full((3, 1), 0.9), np.array([1.0]), stamps)
    online = Recognizer(spec)
    assert [online.update_similarities(row, t).done for row, t in zip(data.similarities, stamps)] == \
        Recognizer(spec).replay(data)[2].tolist() == [False, True, True]


@pytest.mark.parametrize("fps", [10.0, None])
def test_online_equals_offline_with_a_baseline(fps):
    data = synthetic_similarities("late", n_frames=900, n_prompts=12, seed=3)
    if fps is None:
        stamps = np.cumsum(np.random.default_rng(1).uniform(0.05, 0.3, data.n_frames))
        data = SimilarityData(data.similarities, data.polarity, stamps)
    spec = calibrate(data, "all", baseline_seconds=7.0)
    assert spec.baseline.level == pytest.approx(
        Recognizer(spec).weighted(data.similarities[data.timestamps < data.timestamps[0] + 7.0]).mean())
    shifted = SimilarityData(data.similarities - 0.004, data.polarity, data.timestamps, data.fps)
    values, averages, done = Recognizer(spec).replay(shifted)
    online = Recognizer(spec)
    readings = [online.update_similarities(row, t) for row, t in zip(shifted.similarities, shifted.timestamps)]
    assert [r.value for r in readings] == values.tolist()  # the same floats, not merely close ones
    assert [r.average for r in readings] == averages.tolist()
    assert [r.done for r in readings] == done.tolist() and done.any()
    weighted = Recognizer(spec).weighted(shifted.similarities)
    expected = moving_average(weighted, window_starts(shifted.timestamps, 3.0, shifted.fps))
    late = len(weighted) - 1  # long after the baseline: the mean of its frames, less the calibration's level
    shift = weighted[shifted.timestamps < shifted.timestamps[0] + 7.0].mean() - spec.baseline.level
    assert averages[late] == pytest.approx((expected[late] - spec.a_min - shift) / (spec.a_max - spec.a_min))


def test_reset_starts_a_new_baseline():
    recognizer = Recognizer(baseline_spec(seconds=2.0))
    for t in range(4):
        recognizer.update_similarities(np.array([0.0]), float(t))
    recognizer.reset()
    first = recognizer.update_similarities(np.array([0.5]), 10.0)
    assert not first.done and first.value == pytest.approx(0.0)  # anchored on its own first frame


@pytest.mark.parametrize("change, message", [
    (lambda d: d["prompts"].__setitem__(0, "flames"), "prompts differ"),
    (lambda d: d["prompts"].__setitem__(0, "water"), "prompts differ"),  # sorts after "steam"
    (lambda d: d.update(encoder="openclip:other"), "encoder differ"),
    (lambda d: d.update(roi=(0.0, 0.0, 0.5, 0.5)), "roi differ"),
])
def test_recordings_encoded_differently_are_refused_by_name(change, message):
    first = kitchen((0.03, 0.03), 1)
    fields = dict(similarities=first.similarities, polarity=first.polarity, timestamps=first.timestamps,
                  fps=first.fps, prompts=list(first.prompts), t_data=first.t_data, encoder=None, roi=None)
    change(fields)
    fields["prompts"] = tuple(fields["prompts"])
    with pytest.raises(CookbotError, match=message) as err:
        calibrate([first, SimilarityData(**fields)], source=["a.npz", "b.npz"], settings=QUICK)
    assert str(err.value).startswith("b.npz: ") and "a.npz" in str(err.value) and "\n" not in str(err.value)


def test_recordings_encoded_alike_are_taken_however_their_fields_were_made():
    """Equal, not identical: an encoder name and a crop read from two files are distinct objects."""
    recordings = []
    for seed in (1, 2):
        data = kitchen((0.03, 0.03), seed)
        recordings.append(SimilarityData(data.similarities, data.polarity, data.timestamps, data.fps,
                                         prompts=data.prompts, encoder="".join(["openclip:", "cookbot-sim"]),
                                         roi=tuple([0.0, 0.0, 0.5, 0.5])))
    assert recordings[0].encoder is not recordings[1].encoder and recordings[0].roi is not recordings[1].roi
    spec = calibrate(recordings, "all")
    assert (spec.encoder, spec.roi) == ("openclip:cookbot-sim", (0.0, 0.0, 0.5, 0.5))


def test_the_prompt_texts_come_from_any_recording_that_has_them():
    texts = kitchen((0.03, 0.03), 1)
    unnamed = SimilarityData(texts.similarities, texts.polarity, texts.timestamps, texts.fps, t_data=texts.t_data)
    spec = calibrate([unnamed, texts], "all")
    assert [p.text for p in spec.prompts] == ["steam", "bubbles"]
    assert [p.text for p in calibrate([unnamed, unnamed], "all").prompts] == ["prompt 0", "prompt 1"]


def test_a_baseline_as_long_as_a_recording_is_refused():
    with pytest.raises(CookbotError, match="short.npz: the 60 s baseline is not shorter than the recording"):
        calibrate([kitchen((0.03, 0.03), 1, n_frames=700), kitchen((0.03, 0.03), 2)], baseline_seconds=60.0,
                  source=["long.npz", "short.npz"], settings=QUICK)
    short = kitchen((0.03, 0.03), 2)
    with pytest.raises(CookbotError, match=f"the {short.duration:g} s baseline is not shorter"):
        calibrate([kitchen((0.03, 0.03), 1, n_frames=700), short], "all", baseline_seconds=short.duration)
    with pytest.raises(CookbotError, match="at least one recording"):
        calibrate([])


def test_recordings_without_names_are_numbered_from_1():
    spec = calibrate([kitchen((0.03, 0.03), 1), kitchen((0.02, 0.03), 2), kitchen((0.03, 0.02), 3)], "all")
    assert [r.source for r in spec.calibration.recordings] == ["recording 1", "recording 2", "recording 3"]


def test_the_file_keeps_the_recordings_frame_rate_only_where_they_share_one():
    """A shared rate makes the window a frame count, as in the paper; recordings at different rates
    leave it to the timestamps (``fps`` None)."""
    slower = kitchen((0.02, 0.03), 2)
    slower = SimilarityData.at_fps(slower.similarities, slower.polarity, 5.0, prompts=slower.prompts)
    assert calibrate([kitchen((0.03, 0.03), 1), kitchen((0.02, 0.03), 2)], "all").fps == 10.0
    assert calibrate([kitchen((0.03, 0.03), 1), slower], "all").fps is None


def test_the_file_keeps_the_baseline_and_the_recordings(tmp_path):
    spec = calibrate([kitchen((0.03, 0.03), 1), kitchen((0.02, 0.03), 2)], "one", baseline_seconds=10.0,
                     source=["a.npz", "b.npz"])
    path = tmp_path / "r.yaml"
    spec.save(path)
    assert load_recognizer(path) == spec
    raw = yaml.safe_load(path.read_text())
    assert set(raw["baseline"]) == {"seconds", "level", "follow"} and len(raw["calibration"]["recordings"]) == 2
    raw["baseline"].update(seconds=0, follow=1.5)
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises(CookbotError) as err:
        load_recognizer(path)
    assert "baseline.seconds" in str(err.value) and "baseline.follow" in str(err.value)


def test_a_baseline_written_without_follow_moves_the_whole_scaling(tmp_path):
    """A hand-written file may leave ``follow`` out: the scaling then moves with the baseline as a
    whole (follow 1, as under other light), so a kitchen lifted by 0.2 reads as the calibration's did."""
    path = tmp_path / "r.yaml"
    baseline_spec(seconds=2.0, level=0.1, follow=0.5).save(path)
    raw = yaml.safe_load(path.read_text())
    del raw["baseline"]["follow"]
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    lifted = Recognizer(load_recognizer(path))
    readings = [lifted.update_similarities(np.array([value + 0.2]), float(t))
                for t, value in enumerate([0.1, 0.1, 0.1, 0.5, 0.9])]
    assert [r.value for r in readings] == pytest.approx([0.1, 0.1, 0.1, 0.5, 0.9])


def two_recordings_as_written() -> dict:
    """A recognizer calibrated on two recordings, as its file holds it."""
    spec = calibrate([kitchen((0.03, 0.03), 1), kitchen((0.02, 0.03), 2)], "all", source=["a.npz", "b.npz"])
    return spec.model_dump(mode="json")


def test_a_file_listing_a_single_calibration_recording_is_refused():
    """One recording is named by ``calibration.source``; ``recordings`` lists several or is absent."""
    raw = two_recordings_as_written()
    del raw["calibration"]["recordings"][1]
    with pytest.raises(ValueError, match="calibration.recordings"):
        RecognizerSpec.model_validate(raw)


@pytest.mark.parametrize("field, lowest, refused", [("E", 0.0, -0.5), ("frames", 2, 1)])
def test_each_calibration_recording_field_has_its_lowest_value(field, lowest, refused):
    raw = two_recordings_as_written()
    raw["calibration"]["recordings"][0][field] = lowest
    assert RecognizerSpec.model_validate(raw).calibration.recordings[0].model_dump()[field] == lowest
    raw["calibration"]["recordings"][0][field] = refused
    with pytest.raises(ValueError, match=f"recordings.0.{field}"):
        RecognizerSpec.model_validate(raw)


def test_cli_calibrates_on_several_similarity_files(cookbot, tmp_path):
    for name, gains in (("a", (0.05, 0.03)), ("b", (0.015, 0.03))):
        save_similarities(tmp_path / f"{name}.npz", kitchen(gains, {"a": 1, "b": 2}[name]))
    done = cookbot("calibrate", "--similarities", "a.npz", "--similarities", "b.npz", "--method", "one",
                   "--baseline", "5", "--out", "r.yaml", "--json")
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert len(result["E_per_recording"]) == 2 and min(result["E_per_recording"]) == result["E"]
    assert result["baseline"]["seconds"] == 5.0
    spec = load_recognizer(tmp_path / "r.yaml")
    assert [r.source for r in spec.calibration.recordings] == ["a.npz", "b.npz"]
    assert [p.text for p in spec.prompts if p.weight] == ["bubbles"]
    save_similarities(tmp_path / "c.npz", SimilarityData.at_fps(np.zeros((600, 1)) + np.arange(600)[:, None],
                                                                np.array([1.0]), 10.0))
    refused = cookbot("calibrate", "--similarities", "a.npz", "--similarities", "c.npz", "--out", "bad.yaml")
    assert refused.returncode == 2 and refused.stderr.count("\n") == 1 and "c.npz: its prompts differ" in refused.stderr
    assert not (tmp_path / "bad.yaml").exists()
    negative = cookbot("calibrate", "--similarities", "a.npz", "--baseline", "-1", "--out", "bad.yaml")
    assert negative.returncode == 2 and "--baseline" in negative.stderr
