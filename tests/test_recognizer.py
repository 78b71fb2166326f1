import math
import time
from collections import deque

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import AT_THRESHOLD, exact_spec
from cookbot.errors import CookbotError
from cookbot.perception.calibration import calibrate, evaluate
from cookbot.perception.curves import EDGE_TOLERANCE
from cookbot.perception.optimize import GASettings
from cookbot.perception.recognizer import Recognizer, WeightedPrompt, WindowSum, load_recognizer
from cookbot.perception.similarity import SimilarityData
from cookbot.perception.synthetic import synthetic_similarities

QUICK = GASettings(population=30, generations=8)


@pytest.fixture(scope="module")
def spec(boiling):
    return calibrate(boiling, "ga", name="water_boiling", source="boiling.npz", settings=QUICK, seed=1)


def test_file_round_trip(spec, tmp_path):
    path = tmp_path / "water_boiling.yaml"
    spec.save(path)
    assert load_recognizer(path) == spec
    assert sum(p.weight for p in spec.prompts) == pytest.approx(1.0)


@pytest.mark.parametrize("change, message", [
    (lambda d: d.update(a_max=d["a_min"]), "a_max"),
    (lambda d: d["prompts"][0].update(polarity=0), "prompts.0.polarity"),
    (lambda d: d.update(window_seconds=-1), "window_seconds"),
    (lambda d: d.pop("fit"), "fit"),
    (lambda d: d.update(surprise=1), "surprise"),
    (lambda d: d.update(cookbot_recognizer=9), "format version 9"),
    (lambda d: d.update(a_min=-1e300), "a_min: Input should be greater than or equal to -1000000"),
    (lambda d: d.update(a_max=1e300), "a_max: Input should be less than or equal to 1000000"),
    (lambda d: d.update(baseline={"seconds": 3.0, "level": 1e308}), "baseline.level: Input should be less than"),
])
def test_invalid_file_names_the_field(spec, tmp_path, change, message):
    raw = spec.model_dump(mode="json")
    change(raw)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises(CookbotError, match=message) as err:
        load_recognizer(path)
    assert str(path) in str(err.value) and "\n" not in str(err.value)


def test_online_equals_offline_at_a_fixed_rate(spec):
    data = synthetic_similarities("late", n_frames=1200, n_prompts=24, seed=5)
    values, averages, done = Recognizer(spec).replay(data)
    online = Recognizer(spec)
    readings = [online.update_similarities(row, t) for row, t in zip(data.similarities, data.timestamps)]
    assert [r.value for r in readings] == values.tolist()  # the same floats, not merely close ones
    assert [r.average for r in readings] == averages.tolist()
    assert [r.done for r in readings] == done.tolist()
    first = next(i for i, r in enumerate(readings) if r.done)
    assert averages[first] >= spec.threshold > averages[first - 1]
    assert all(r.done for r in readings[first:])  # done latches


def test_online_equals_offline_on_irregular_frames(boiling):
    rng = np.random.default_rng(2)
    stamps = np.cumsum(rng.uniform(0.5, 4.0, 80))
    data = SimilarityData(boiling.similarities[::15][:80], boiling.polarity, stamps)
    spec = calibrate(data, "all", window_seconds=6.0)
    values, averages, _ = Recognizer(spec).replay(data)
    online = Recognizer(spec)
    got = [online.update_similarities(row, t).average for row, t in zip(data.similarities, stamps)]
    assert got == averages.tolist()
    assert averages[10] == pytest.approx(values[np.flatnonzero(stamps > stamps[10] - 6.0)[0]:11].mean())


def test_update_with_embeddings_uses_prompt_embeddings(spec):
    rng = np.random.default_rng(0)
    texts = rng.normal(size=(len(spec.prompts), 8))
    image = rng.normal(size=8)
    with_embeddings = Recognizer(spec, prompt_embeddings=texts).update(image, 0.0)
    with_rows = Recognizer(spec).update_similarities(texts @ image, 0.0)
    assert with_embeddings == with_rows
    with pytest.raises(CookbotError, match="no prompt embeddings"):
        Recognizer(spec).update(image, 0.0)


def test_evaluate_reports_detection_and_a_miss(spec, boiling):
    judgement = evaluate(spec, boiling)
    assert judgement.t_detected is not None
    assert judgement.t_diff == pytest.approx(abs(judgement.t_detected - boiling.t_data))
    flat = SimilarityData.at_fps(np.zeros_like(boiling.similarities) + 0.2, boiling.polarity, 10.0)
    miss = evaluate(spec, flat, t_data=100.0)
    assert miss.t_detected is None and miss.t_diff is None


def test_evaluate_refuses_another_prompt_set(spec, boiling):
    other = SimilarityData.at_fps(boiling.similarities[:, :5], boiling.polarity[:5], 10.0)
    with pytest.raises(CookbotError, match="has 5 prompts but recognizer 'water_boiling' has 24"):
        evaluate(spec, other)


def test_evaluate_refuses_other_prompt_texts_or_another_crop(spec, boiling):
    """Another recipe's prompts, as many and of the same signs (water's weights on the egg's prompts), or frames
    cropped otherwise, were scored without a word."""
    texts = tuple(prompt.text for prompt in spec.prompts)
    same = SimilarityData.at_fps(boiling.similarities, boiling.polarity, 10.0, prompts=texts)
    assert evaluate(spec, same).t_detected is not None
    for data, differs in [
        (SimilarityData.at_fps(boiling.similarities, boiling.polarity, 10.0, prompts=("egg",) + texts[1:]),
         "prompt texts"),
        (SimilarityData.at_fps(boiling.similarities, boiling.polarity, 10.0, prompts=("a pot",) + texts[1:]),
         "prompt texts"),  # sorting before the recognizer's first ("changed state, ..."), as "egg" sorts after
        (SimilarityData.at_fps(boiling.similarities, boiling.polarity, 10.0, roi=(0.0, 0.0, 0.5, 0.5)), "crop (roi)"),
        (SimilarityData.at_fps(boiling.similarities, boiling.polarity, 10.0, prompts=texts[::-1], roi=(0, 0, 1, 1)),
         "prompt texts and crop (roi)")]:
        with pytest.raises(CookbotError) as raised:
            evaluate(spec, data, source="s.npz")
        assert str(raised.value) == (f"s.npz: its {differs} differ from those of recognizer 'water_boiling'; encode "
                                     f"the recording with the recognizer's (evaluate --recording does)")
    cropped = spec.model_copy(update={"roi": [0.0, 0.0, 0.5, 0.5]})
    assert evaluate(cropped, SimilarityData.at_fps(boiling.similarities, boiling.polarity, 10.0,
                                                   roi=(0.0, 0.0, 0.5, 0.5))).t_detected is not None
    with pytest.raises(CookbotError, match="crop"):
        evaluate(cropped, boiling)


def test_caution_only_when_the_calibrated_change_is_near_or_past_the_recordings_ends(spec, boiling):
    from cookbot.perception.calibration import fit_caution

    assert fit_caution(spec) is None
    frames, alpha = spec.calibration.frames, spec.fit.alpha
    # The same slope, moved so that it reaches the threshold 2 % of the recording before its end.
    late = spec.fit.model_copy(update={"beta": 0.98 * frames - np.log(4) / alpha})
    near = fit_caution(spec.model_copy(update={"fit": late}))
    assert near is not None and "within 5% of the recording's ends" in near
    rng = np.random.default_rng(0)
    still = SimilarityData.at_fps(rng.normal(0.2, 0.01, (600, 4)), np.array([1.0, -1.0, 1.0, -1.0]), 10.0)
    noise = calibrate(still, "all", name="still")
    assert noise.fit.E == 0.0 and "no change inside the recording" in fit_caution(noise)


def test_evaluate_says_whether_the_fitted_change_lies_inside_the_recording(spec, boiling):
    assert evaluate(spec, boiling).inside
    rng = np.random.default_rng(1)
    still = SimilarityData.at_fps(rng.normal(0.2, 0.01, (600, boiling.n_prompts)), boiling.polarity, 10.0)
    judgement = evaluate(spec, still)
    assert not judgement.inside and judgement.score == 0.0


@pytest.mark.parametrize("fps", [1.0, None], ids=["fixed rate", "by timestamps"])
def test_online_recognizer_is_done_when_the_average_is_exactly_the_threshold(fps):
    recognizer = Recognizer(exact_spec(0.75, fps))
    readings = [recognizer.update_similarities(np.array([v]), float(t)) for t, v in enumerate(AT_THRESHOLD)]
    assert readings[4].average == 0.75 and readings[3].average < 0.75
    assert [r.done for r in readings] == [False] * 4 + [True] * 3


def test_evaluate_detects_at_the_frame_whose_average_is_exactly_the_threshold():
    data = SimilarityData.at_fps(np.array(AT_THRESHOLD)[:, None], np.array([1.0]), fps=1.0)
    judgement = evaluate(exact_spec(0.75), data, t_data=4.0)
    assert judgement.averages[4] == 0.75
    assert judgement.t_detected == 4.0 and judgement.t_diff == 0.0


def _with(spec, **changes):
    """``spec``'s fields as the file holds them, with ``changes`` (dotted names reach into the fit,
    the calibration and the first prompt), validated again."""
    raw = spec.model_dump(mode="json")
    for name, value in changes.items():
        *parents, leaf = name.split("__")
        target = raw
        for parent in parents:
            target = target[parent][0] if parent == "prompts" else target[parent]
        target[leaf] = value
    return type(spec).model_validate(raw)


@pytest.mark.parametrize("field, lowest, refused", [
    ("prompts__text", "a", ""), ("name", "a", ""), ("look_at", "a", ""),
    ("fit__alpha", 0.0, -0.5), ("fit__beta", 0.0, -0.5), ("fit__alpha_per_second", 0.0, -0.5),
    ("fit__sigma", 0.0, -0.5), ("fit__E", 0.0, -0.5),
    ("calibration__frames", 2, 1), ("calibration__seconds", 0.0, -0.5),
    ("threshold", 1e-9, 0.0), ("window_seconds", 0.0, -0.5),
])
def test_each_field_has_its_lowest_value(field, lowest, refused):
    spec = exact_spec()
    assert _with(spec, **{field: lowest}) is not None
    with pytest.raises(ValueError, match=field.split("__")[-1]):
        _with(spec, **{field: refused})


def test_a_recognizer_needs_a_prompt_a_positive_weight_and_a_max_above_a_min():
    spec = exact_spec()
    with pytest.raises(ValueError, match="prompts"):
        _with(spec, prompts=[])
    with pytest.raises(ValueError, match="at least one weight must be positive"):
        _with(spec, prompts__weight=0.0)
    for a_max in (0.0, -0.5):  # a_min is 0
        with pytest.raises(ValueError, match="must be greater than a_min"):
            _with(spec, a_max=a_max)


def test_weights_are_relative():
    """A file whose weights do not sum to 1 (written by hand) means the same normalised weights."""
    rows = np.array([[0.2, 0.6], [0.9, 0.1], [0.5, 0.5]])
    halves = exact_spec().model_copy(update={"prompts": [
        WeightedPrompt(text="boiling water", polarity=1, weight=1.0),
        WeightedPrompt(text="calm water", polarity=-1, weight=1.0)]})
    quarters = halves.model_copy(update={"prompts": [p.model_copy(update={"weight": 0.25}) for p in halves.prompts]})
    expected = (rows[:, 0] - rows[:, 1]) / 2
    assert Recognizer(halves).weighted(rows) == pytest.approx(expected, rel=1e-12)
    assert Recognizer(quarters).weighted(rows) == pytest.approx(expected, rel=1e-12)


def test_a_window_of_zero_seconds_averages_one_frame():
    """As the paper's onion recognizer (--window 0): online, offline, fixed rate or not."""
    for fps in (1.0, None):
        spec = exact_spec(fps=fps).model_copy(update={"window_seconds": 0.0})
        recognizer = Recognizer(spec)
        online = [recognizer.update_similarities(np.array([v]), float(t)).average for t, v in enumerate(AT_THRESHOLD)]
        data = SimilarityData.at_fps(np.array(AT_THRESHOLD)[:, None], np.array([1.0]), fps=1.0)
        assert online == AT_THRESHOLD and Recognizer(spec).replay(data)[1].tolist() == AT_THRESHOLD


def test_the_file_keeps_its_field_order_and_writes_text_as_it_is(tmp_path):
    spec = exact_spec().model_copy(update={"prompts": [
        WeightedPrompt(text="des œufs au plat", polarity=1, weight=1.0)]})
    path = tmp_path / "eggs.yaml"
    spec.save(path)
    text = path.read_text(encoding="utf-8")
    assert text.startswith("cookbot_recognizer: 1\nname: exact\n") and "des œufs au plat" in text
    assert load_recognizer(path) == spec


def test_a_frame_exactly_one_window_old_leaves_the_window_online_as_offline():
    """The window is ``(t - window, t]``, its edge blurred by EDGE_TOLERANCE: a frame at
    ``t - window + EDGE_TOLERANCE`` is out, online as in `window_starts`."""
    spec = exact_spec(fps=None)  # a 3 s window by timestamps
    stamps = [EDGE_TOLERANCE, 1.0, 3.0]
    data = SimilarityData(np.array([[1.0], [0.0], [0.0]]), np.array([1.0]), np.array(stamps))
    recognizer = Recognizer(spec)
    online = [recognizer.update_similarities(row, t).average for row, t in zip(data.similarities, stamps)]
    assert online == Recognizer(spec).replay(data)[1].tolist() == [1.0, 0.5, 0.0]


def test_frames_dropped_online_do_not_stretch_the_window_past_its_seconds():
    """Calibrated at 1 fps (a 3-frame window): frames 2 s apart (a busy machine keeps half) average the
    last 3 s, not the last 3 frames (6 s), so the reading does not lag."""
    recognizer = Recognizer(exact_spec(fps=1.0))
    readings = [recognizer.update_similarities(np.array([v]), t) for t, v in ((0.0, 0.0), (2.0, 0.0), (4.0, 1.0))]
    assert readings[-1].average == 0.5  # frames at 2 s and 4 s; the one at 0 s is out of (1, 4]


@pytest.mark.parametrize("timing", ["5 fps", "frames dropped"])
def test_a_recording_timed_unlike_the_calibration_is_replayed_as_the_robot_would_see_it(timing):
    """Calibrated at 10 fps (a 30-frame window): a recording at 5 fps, or one that keeps every 5th
    frame after a step at 40 s, averages the last 3 s offline as online, so `evaluate` says when a run
    fires. Counting the calibration's 30 frames instead fired 2.4 s and 8.5 s late."""
    spec = exact_spec(0.8, fps=10.0)
    if timing == "5 fps":
        stamps = np.arange(300) / 5.0
    else:
        stamps = np.r_[np.arange(400), np.arange(400, 600, 5)] / 10.0
    step = {"5 fps": 30.0, "frames dropped": 40.0}[timing]
    data = SimilarityData((stamps >= step).astype(float)[:, None], np.array([1.0]), stamps)
    values, averages, done = Recognizer(spec).replay(data)
    online = Recognizer(spec)
    readings = [online.update_similarities(row, t) for row, t in zip(data.similarities, stamps)]
    assert [r.average for r in readings] == averages.tolist() and [r.done for r in readings] == done.tolist()
    expected = {"5 fps": 32.2, "frames dropped": 43.0}[timing]  # 80 % of the frames of (t - 3 s, t] are 1
    assert evaluate(spec, data).t_detected == pytest.approx(expected)


def test_an_average_exactly_at_the_threshold_after_an_hour_of_frames_fires_offline_as_online():
    """A level of exactly 0.8 from 59 min 50 s on, after an hour of 0.3: every average of a window
    wholly on that level is 0.8 exactly, offline as online. Running totals of the hour made it
    0.79999999999927 and `evaluate` found nothing."""
    stamps = np.arange(36_100) / 10.0
    data = SimilarityData(np.where(stamps >= 3590.0, 0.8, 0.3)[:, None], np.array([1.0]), stamps)
    spec = exact_spec(0.8, fps=10.0)
    judgement = evaluate(spec, data)
    assert set(judgement.averages[35_929:].tolist()) == {0.8}
    assert judgement.t_detected == pytest.approx(3592.9)  # the first window of 30 frames all at 0.8


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.booleans(), st.floats(-1e6, 1e6) | st.sampled_from([0.1, 0.8, 1e-17, -0.3])),
                max_size=120))
def test_a_window_sum_is_the_exact_sum_of_the_values_in_it(steps):
    """Values enter a window and the oldest leave, in any order and of any sizes: its total is always
    `math.fsum` of those still in it, the correctly rounded sum, however many have passed through."""
    window, inside = WindowSum(), deque()
    for enters, value in steps:
        if enters or not inside:
            window.add(value)
            inside.append(value)
        else:
            window.remove(inside.popleft())
        assert window.total == math.fsum(inside)


def test_a_camera_faster_than_the_calibration_averages_as_many_frames_as_it_did():
    """Calibrated at 1 fps with a 1 s window (one frame): frames 0.5 s apart average one frame, not
    the two of the last second, online as offline (where `window_starts` counts frames)."""
    spec = exact_spec(fps=1.0).model_copy(update={"window_seconds": 1.0})
    stamps, values = [0.0, 0.5, 1.0, 1.5], [0.0, 0.0, 1.0, 1.0]
    recognizer = Recognizer(spec)
    online = [recognizer.update_similarities(np.array([v]), t).average for t, v in zip(stamps, values)]
    data = SimilarityData(np.array(values)[:, None], np.array([1.0]), np.array(stamps))
    assert online == Recognizer(spec).replay(data)[1].tolist() == values
    # So too for a window of more frames than Python keeps one object of each count for (257 and up):
    # calibrated at 100 fps over 3 s (300 frames), frames at 200 fps average their last 300.
    spec = exact_spec(fps=100.0)
    stamps = np.arange(1000) / 200.0
    recognizer = Recognizer(spec)
    online = [recognizer.update_similarities(np.array([t]), t).average for t in stamps]
    assert online[-1] == pytest.approx(stamps[-300:].mean())


def test_a_reading_is_frozen():
    reading = Recognizer(exact_spec()).update_similarities(np.array([0.5]), 0.0)
    with pytest.raises(AttributeError):
        reading.done = True


def _late(n_frames=400, n_prompts=6, start=5.0, fps=10.0):
    data = synthetic_similarities("late", n_frames=n_frames, n_prompts=n_prompts, seed=3)
    return SimilarityData(data.similarities, data.polarity, start + np.arange(n_frames) / fps, fps)


def test_the_fit_is_also_given_in_seconds():
    data = _late(start=5.0, fps=10.0)
    fit = calibrate(data, "all").fit
    assert fit.alpha_per_second == pytest.approx(fit.alpha * 10.0, rel=1e-12)
    assert fit.beta_seconds == pytest.approx(5.0 + (fit.beta - 1) / 10.0, rel=1e-12)  # frame 1 is at 5.0 s
    # Irregular frames: the mean frame period, the duration over the gaps.
    irregular = SimilarityData(data.similarities, data.polarity, 5.0 + np.cumsum(np.full(400, 0.25)) - 0.25)
    fit = calibrate(irregular, "all").fit
    assert fit.alpha_per_second == pytest.approx(fit.alpha / 0.25, rel=1e-9)
    assert fit.beta_seconds == pytest.approx(5.0 + (fit.beta - 1) * 0.25, rel=1e-9)


def parsed(text: str) -> str:
    """``text`` as a new string object, as a command line's or a file's are (not the interned literal)."""
    return "".join(list(text))


def test_each_method_and_what_the_file_records_of_it():
    data = _late()
    ga = calibrate(data, parsed("ga"), settings=QUICK, seed=4)
    one = calibrate(data, parsed("one"))
    everything = calibrate(data, parsed("all"))
    assert (ga.calibration.method, ga.calibration.seed, ga.calibration.settings) == ("ga", 4, QUICK.as_dict())
    assert [p.weight for p in one.prompts].count(1.0) == 1 and sum(p.weight for p in one.prompts) == 1.0
    assert [p.weight for p in everything.prompts] == pytest.approx([1 / 6] * 6)
    for spec, method in ((one, "one"), (everything, "all")):
        assert (spec.calibration.method, spec.calibration.seed, spec.calibration.settings) == (method, None, None)
    for unknown in ("aaa", "zzz", "GA"):
        with pytest.raises(CookbotError, match=f"unknown optimisation method '{unknown}'"):
            calibrate(data, unknown)
    with pytest.raises(TypeError):  # the options are keyword-only
        calibrate(data, "all", "name")


def test_calibrate_names_the_recording_when_no_source_is_given():
    short = SimilarityData.at_fps(np.ones((10, 2)), np.array([1.0, -1.0]), fps=10.0)
    with pytest.raises(CookbotError, match=r"^recording: recording of 10 frames"):
        calibrate(short, "all")
    with pytest.raises(CookbotError, match=r"^short.npz: recording of 10 frames"):
        calibrate(short, "all", source="short.npz")


def test_evaluate_refuses_more_prompts_or_another_encoder(spec, boiling):
    more = SimilarityData.at_fps(np.hstack([boiling.similarities, boiling.similarities[:, :1]]),
                                 np.append(boiling.polarity, 1.0), 10.0)
    with pytest.raises(CookbotError, match="^similarities: has 25 prompts but recognizer 'water_boiling' has 24"):
        evaluate(spec, more)
    flipped = SimilarityData.at_fps(boiling.similarities, -boiling.polarity, 10.0)
    with pytest.raises(CookbotError, match="^similarities: prompt polarities differ from recognizer 'water_boiling'"):
        evaluate(spec, flipped)
    named = spec.model_copy(update={"encoder": "openclip:A/1"})
    other = SimilarityData.at_fps(boiling.similarities, boiling.polarity, 10.0, encoder="openclip:B/2")
    with pytest.raises(CookbotError, match=r"^similarities: encoded with 'openclip:B/2' but recognizer "):
        evaluate(named, other)
    with pytest.raises(CookbotError, match=r"encoded with 'openclip:A/1' but recognizer 'water_boiling' was "
                                           r"calibrated with 'openclip:B/2'"):
        evaluate(spec.model_copy(update={"encoder": "openclip:B/2"}),
                 SimilarityData.at_fps(boiling.similarities, boiling.polarity, 10.0, encoder="openclip:A/1"))
    unnamed = SimilarityData.at_fps(boiling.similarities, boiling.polarity, 10.0)  # either side may not know
    assert evaluate(named, unnamed).t_detected is not None and evaluate(spec, other).t_detected is not None
    same = SimilarityData.at_fps(boiling.similarities, boiling.polarity, 10.0, encoder=parsed("openclip:A/1"))
    assert evaluate(named, same).t_detected is not None


def test_the_caution_begins_exactly_at_the_edge_margin():
    from cookbot.perception.calibration import EDGE_MARGIN, fit_caution

    spec = exact_spec()
    frames = 101  # margins in hundredths of the recording

    def caution(beta):
        fit = spec.fit.model_copy(update={"alpha": 1.0, "beta": beta})
        calibration = spec.calibration.model_copy(update={"frames": frames})
        return fit_caution(spec.model_copy(update={"fit": fit, "calibration": calibration}))

    assert 5 / 100 == EDGE_MARGIN and caution(6.0) is None  # the centre 5 frames (5 %) from the first
    assert "within 5% of the recording's ends" in caution(5.5)
    assert "within 5% of the recording's ends" in caution(1.0)  # on the first frame: inside, just
    assert "no change inside the recording" in caution(0.5)


def test_calibrate_refuses_a_flat_recording_and_records_its_seed_and_time():
    flat = SimilarityData.at_fps(np.full((50, 2), 0.25), np.array([1.0, -1.0]), fps=10.0)
    with pytest.raises(CookbotError, match="^recording: the weighted similarity is flat; nothing to calibrate on"):
        calibrate(flat, "all")
    # A change too small to scale (subnormal: 1 / range overflows) is flat too; it was a pydantic traceback.
    faint = _late()
    faint = SimilarityData(faint.similarities * 1e-320, faint.polarity, faint.timestamps, faint.fps)
    for method in ("all", "ga"):
        with pytest.raises(CookbotError, match="the weighted similarity is flat"):
            calibrate(faint, method, settings=QUICK)
    data = _late()
    started = time.perf_counter()
    spec = calibrate(data, "ga", settings=QUICK)
    took = time.perf_counter() - started
    assert spec.calibration.seed == 0 and 0 <= spec.calibration.seconds <= took


def test_a_recognizer_of_many_prompts_evaluates_data_of_as_many():
    data = synthetic_similarities("late", n_frames=200, n_prompts=300, seed=0)
    assert evaluate(calibrate(data, "all"), data).values.shape == (200,)


def test_a_judgement_is_frozen(spec, boiling):
    judgement = evaluate(spec, boiling)
    with pytest.raises(AttributeError):
        judgement.t_detected = 0.0


def test_calibrate_records_what_the_camera_should_watch(boiling, tmp_path):
    spec = calibrate(boiling, "all", name="water_boiling", look_at="pot")
    spec.save(tmp_path / "r.yaml")
    assert load_recognizer(tmp_path / "r.yaml").look_at == "pot"
    assert calibrate(boiling, "all", name="water_boiling").look_at is None
