import dataclasses
import re

import numpy as np
import pytest

from cookbot.errors import CookbotError
from cookbot.perception.similarity import SimilarityData, load_similarities, save_similarities


def test_round_trip_keeps_every_field(boiling, tmp_path):
    path = tmp_path / "s.npz"
    save_similarities(path, boiling)
    loaded = load_similarities(path)
    assert np.array_equal(loaded.similarities, boiling.similarities)
    assert np.array_equal(loaded.timestamps, boiling.timestamps)
    assert (loaded.fps, loaded.prompts, loaded.t_data) == (boiling.fps, boiling.prompts, boiling.t_data)


def test_fps_alone_gives_timestamps(tmp_path):
    path = tmp_path / "s.npz"
    np.savez(path, similarities=np.ones((5, 2)), polarity=[1, -1], fps=2.0)
    assert load_similarities(path).timestamps.tolist() == [0.0, 0.5, 1.0, 1.5, 2.0]


@pytest.mark.parametrize("fields, message", [
    (dict(similarities=np.ones(5), polarity=[1], fps=10.0), "T x N matrix"),
    (dict(similarities=np.ones((5, 2)), polarity=[1, -1, 1], fps=10.0), "one entry per prompt"),
    (dict(similarities=np.ones((5, 2)), polarity=[1, 0], fps=10.0), "must be \\+1 or -1"),
    (dict(similarities=np.full((5, 2), np.nan), polarity=[1, -1], fps=10.0), "NaN"),
    (dict(similarities=np.ones((5, 2)), polarity=[1, -1]), "needs field 'fps' or field 'timestamps'"),
    (dict(similarities=np.ones((3, 2)), polarity=[1, -1], timestamps=[0, 2, 1]), "strictly increasing"),
    (dict(polarity=[1, -1], fps=10.0), "missing field 'similarities'"),
    (dict(similarities=np.ones((5, 2)), polarity=[1, -1], fps=-1.0), "'fps' must be a frame rate from 0.0001 to 1000"),
])
def test_bad_files_name_the_field(tmp_path, fields, message):
    path = tmp_path / "bad.npz"
    np.savez(path, **fields)
    with pytest.raises(CookbotError, match=message):
        load_similarities(path)


GOOD = dict(similarities=np.ones((5, 2)), polarity=[1, -1], fps=10.0)


@pytest.mark.parametrize("field, value, message", [
    ("roi", np.float64(0.5), "field 'roi' must be a list of real numbers, got shape () of float64"),
    ("roi", np.array([0.1, 0.2]), "field 'roi': must be 4 numbers (left, top, right, bottom), got 2"),
    ("roi", np.array([0.9, 0.9, 0.1, 0.1]), "field 'roi': [0.9, 0.9, 0.1, 0.1] must satisfy 0 <= left < right"),
    ("prompts", np.array("one"), "field 'prompts' must be a list of strings, got shape () of <U3"),
    ("encoder", np.array(["a", "b"]), "field 'encoder' must be one string, got shape (2,) of <U1"),
    ("fps", np.complex128(1 + 2j), "field 'fps' must be one real number, got shape () of complex128"),
    ("fps", 1e300, "field 'fps' must be a frame rate from 0.0001 to 1000, got 1e+300"),
    ("t_data", np.nan, "field 't_data' must be a finite number of seconds, got nan"),
    ("similarities", np.array([["a", "b"]] * 5), "field 'similarities' must be a T x N matrix of real numbers"),
    ("similarities", np.array([[0.1, 0.2]] * 3 + [[0.3, -1e300]] * 2), "field 'similarities' holds numbers past "
                                                                        "1e+06 either side of 0 (first at frame 3), "
                                                                        "which no similarity reaches"),
    ("similarities", np.array([[1e6, -1e6]] * 2 + [[0.0, np.nextafter(-1e6, -np.inf)]] * 3),
     "field 'similarities' holds numbers past 1e+06 either side of 0 (first at frame 2)"),  # 1e6 itself is kept
])
def test_malformed_fields_are_named(tmp_path, field, value, message):
    """F-19: each of these crashed (TypeError, a pydantic traceback after the GA) or was silently kept."""
    path = tmp_path / "bad.npz"
    np.savez(path, **{**GOOD, field: value})
    with pytest.raises(CookbotError) as raised:
        load_similarities(path)
    assert str(raised.value).startswith(f"{path}: {message}") and "\n" not in str(raised.value)


@pytest.mark.parametrize("content, message", [
    (b"", "not a readable .npz similarity file (No data left in file)"),
    (b"\x80\x04K\x01.", "it holds pickled objects, which cookbot never loads"),
])
def test_empty_and_pickled_files(tmp_path, content, message):
    (tmp_path / "bad.npz").write_bytes(content)
    with pytest.raises(CookbotError, match=re.escape(message)):
        load_similarities(tmp_path / "bad.npz")


@pytest.mark.parametrize("content", [b"not a zip", b"similarities,polarity\n0.2,1\n", b"x"])
def test_a_text_file_named_npz_is_said_to_be_no_npz_archive(tmp_path, content):
    """numpy unpickles what is neither a zip nor a .npy, so a text file was said to hold pickled objects."""
    (tmp_path / "s.npz").write_bytes(content)
    with pytest.raises(CookbotError) as raised:
        load_similarities(tmp_path / "s.npz")
    assert str(raised.value) == (f"{tmp_path / 's.npz'}: not a readable .npz similarity file (it is not an .npz "
                                 f"archive, which is a zip of .npy arrays)")


def _npz_with(path, member: str, edit) -> None:
    """A similarity file of `GOOD` and two prompts whose ``member`` (its .npy bytes) is rewritten by ``edit``."""
    import io
    import zipfile

    with zipfile.ZipFile(path, "w") as archive:
        for name, value in {**GOOD, "prompts": ["a", "b"]}.items():
            buffer = io.BytesIO()
            np.save(buffer, np.asarray(value))
            archive.writestr(f"{name}.npy", edit(buffer.getvalue()) if name == member else buffer.getvalue())


@pytest.mark.parametrize("member, edit, message", [
    ("fps", lambda data: b"just text", "field 'fps' is not a numpy array (no .npy header)"),
    ("similarities", lambda data: data.replace(b"(5, 2)", b"(9999999999, 99999)"),
     "field 'similarities' has shape (9999999999, 99999), past the limits of a similarity file (50,000,000 numbers, "
     "1000 prompts)"),
    # No numbers at all, but the frames' times would be built for each of 10^13 frames: 73 TiB.
    ("similarities", lambda data: data.replace(b"(5, 2)", b"(10000000000000, 0)"),
     "field 'similarities' has shape (10000000000000, 0), past the limits of a similarity file (50,000,000 "
     "numbers, 1000 prompts)"),
    ("similarities", lambda data: data.replace(b"(5, 2)", b"(1, 200000)"),  # ONE's prompts x prompts: 298 GiB
     "field 'similarities' has shape (1, 200000), past the limits of a similarity file (50,000,000 numbers, "
     "1000 prompts)"),
    ("prompts", lambda data: data.replace(b"'<U1'", b"'<U0'").replace(b"(2,)", b"(1000000000000,)"),
     "field 'prompts' has shape (1000000000000,), past the limits of a similarity file (50,000,000 numbers, "
     "1000 prompts)"),
    ("prompts", lambda data: data.replace(b"'<U1'", b"'<U100000000'"),  # two texts of 400 MB each
     "field 'prompts' has shape (2,), past the limits of a similarity file (50,000,000 numbers, 1000 prompts)"),
    ("fps", lambda data: data[:6],  # the magic, cut short: an IndexError traceback
     "not a readable .npz similarity file (EOF: reading magic string, expected 8 bytes got 6)"),
])
def test_a_member_without_its_header_or_with_a_lying_one_is_one_line(tmp_path, member, edit, message):
    """numpy returns a member without the .npy magic as bytes, and allocates whatever shape a header
    claims: both were tracebacks (AttributeError, MemoryError). The shapes are checked on the headers, before
    anything is decompressed or built."""
    _npz_with(tmp_path / "bad.npz", member, edit)
    with pytest.raises(CookbotError) as raised:
        load_similarities(tmp_path / "bad.npz")
    assert str(raised.value) == f"{tmp_path / 'bad.npz'}: {message}"


def test_the_limits_on_a_files_size_hold_at_their_bounds(tmp_path, monkeypatch):
    """At most MAX_ELEMENTS numbers in a field and MAX_COLUMNS prompts, both taken; a 2-D field other than
    `similarities` gets its own field's message, and a member in the .npy format 2.0 reads."""
    import cookbot.perception.similarity as module

    monkeypatch.setattr(module, "MAX_ELEMENTS", 10)
    monkeypatch.setattr(module, "MAX_COLUMNS", 2)
    np.savez(tmp_path / "at.npz", **GOOD)  # 5 x 2: ten numbers, two prompts
    assert load_similarities(tmp_path / "at.npz").similarities.shape == (5, 2)
    for name, similarities, polarity in (("similarities", np.ones((11, 1)), [1]), ("similarities", np.ones((3, 3)),
                                                                                  [1, -1, 1])):
        np.savez(tmp_path / "past.npz", similarities=similarities, polarity=polarity, fps=10.0)
        with pytest.raises(CookbotError, match=f"field '{name}' has shape {re.escape(str(similarities.shape))}, past"):
            load_similarities(tmp_path / "past.npz")
    np.savez(tmp_path / "cube.npz", **{**GOOD, "similarities": np.ones((5, 0, 2))})  # no matrix, of no numbers
    with pytest.raises(CookbotError, match=r"field 'similarities' must be a T x N matrix of real numbers, got shape "
                                           r"\(5, 0, 2\)"):
        load_similarities(tmp_path / "cube.npz")
    for field in ("polarity", "timestamps"):  # sorting before and after 'similarities'
        np.savez(tmp_path / "flat.npz", **{**GOOD, field: np.ones((1, 0))})
        with pytest.raises(CookbotError, match=f"field '{field}' must be a list of real numbers, got shape \\(1, 0\\)"):
            load_similarities(tmp_path / "flat.npz")
    import io
    import zipfile

    with zipfile.ZipFile(tmp_path / "v2.npz", "w") as archive:
        for name, value in GOOD.items():
            buffer = io.BytesIO()
            np.lib.format.write_array(buffer, np.asarray(value), version=(2, 0))
            archive.writestr(f"{name}.npy", buffer.getvalue())
    assert load_similarities(tmp_path / "v2.npz").fps == 10.0


def test_a_member_without_a_header_ahead_of_a_field_past_the_limits_leaves_it_checked(tmp_path):
    """The members are checked in the archive's order: one that is no .npy array (its first bytes sorting after
    the magic's, too) does not end the check of those after it."""
    import io
    import zipfile

    buffer = io.BytesIO()
    np.save(buffer, np.ones((5, 2)))
    huge = buffer.getvalue().replace(b"(5, 2)", b"(1, 200000)")
    for raw in (b"just text", b"\xff" * 10):
        with zipfile.ZipFile(tmp_path / "s.npz", "w") as archive:
            archive.writestr("fps.npy", raw)
            archive.writestr("similarities.npy", huge)
        with pytest.raises(CookbotError, match=r"field 'similarities' has shape \(1, 200000\), past the limits"):
            load_similarities(tmp_path / "s.npz")


def test_an_unknown_or_repeated_field_is_refused(tmp_path):
    """A misspelt `timestamp` beside `fps` was dropped without a word (the frames' times lost), and an unused
    400 MB member was decompressed in full."""
    np.savez(tmp_path / "typo.npz", **GOOD, timestamp=np.arange(5.0))
    with pytest.raises(CookbotError) as raised:
        load_similarities(tmp_path / "typo.npz")
    assert str(raised.value) == (f"{tmp_path / 'typo.npz'}: unknown field 'timestamp' (a similarity file has "
                                 f"similarities, polarity, timestamps, fps, prompts, t_data, encoder, roi)")
    import zipfile

    with zipfile.ZipFile(tmp_path / "twice.npz", "a") as archive:  # 'fps' and 'fps.npy'
        np.savez(tmp_path / "base.npz", **GOOD)
        with zipfile.ZipFile(tmp_path / "base.npz") as base:
            for name in base.namelist():
                archive.writestr(name, base.read(name))
            archive.writestr("fps", base.read("fps.npy"))
    with pytest.raises(CookbotError, match=r"twice.npz: field 'fps' is given twice$"):
        load_similarities(tmp_path / "twice.npz")


@pytest.mark.parametrize("flags, method, reason", [
    (0x1, 0, "File 'similarities.npy' is encrypted, password required for extraction"),
    (0x0, 93, "That compression method is not supported"),  # zstd, which Python's zipfile reads from 3.14 only
])
def test_a_member_zipfile_cannot_read_is_one_line(tmp_path, flags, method, reason):
    """Encrypted members and compression methods zipfile lacks were tracebacks (RuntimeError,
    NotImplementedError)."""
    np.savez(tmp_path / "s.npz", **GOOD)
    data = bytearray((tmp_path / "s.npz").read_bytes())
    for header, flag_at, method_at in ((b"PK\x03\x04", 6, 8), (b"PK\x01\x02", 8, 10)):  # local and central
        at = data.find(header)
        while at >= 0:
            data[at + flag_at] |= flags
            if method:
                data[at + method_at:at + method_at + 2] = method.to_bytes(2, "little")
            at = data.find(header, at + 4)
    (tmp_path / "s.npz").write_bytes(bytes(data))
    with pytest.raises(CookbotError) as raised:
        load_similarities(tmp_path / "s.npz")
    assert str(raised.value) == f"{tmp_path / 's.npz'}: not a readable .npz similarity file ({reason})"


def test_calibrate_names_the_bad_field_before_any_work(cookbot, tmp_path):
    np.savez(tmp_path / "roi.npz", **{**GOOD, "roi": np.float64(0.5)})
    result = cookbot("calibrate", "--similarities", "roi.npz", "--out", "r.yaml")
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr == "cookbot: error: roi.npz: field 'roi' must be a list of real numbers, got shape () of float64\n"
    assert not (tmp_path / "r.yaml").exists()


def test_unreadable_and_missing_files(tmp_path):
    (tmp_path / "junk.npz").write_text("not a zip")
    with pytest.raises(CookbotError, match="not a readable .npz"):
        load_similarities(tmp_path / "junk.npz")
    with pytest.raises(CookbotError, match="no such similarity file"):
        load_similarities(tmp_path / "absent.npz")


def test_validate_rejects_timestamps_of_the_wrong_length():
    with pytest.raises(CookbotError, match="one entry per frame"):
        SimilarityData(np.ones((4, 2)), np.array([1.0, -1.0]), np.arange(3.0)).validate()


def test_frames_prompts_and_duration_are_read_off_the_matrix_and_timestamps():
    data = SimilarityData(np.ones((5, 3)), np.array([1, -1, 1]), np.array([2.0, 2.5, 3.5, 4.0, 7.0]))
    assert (data.n_frames, data.n_prompts, data.duration) == (5, 3, 5.0)
    at_fps = SimilarityData.at_fps(np.ones((4, 2)), np.array([1, -1]), 2.0)
    assert at_fps.timestamps.tolist() == [0.0, 0.5, 1.0, 1.5] and at_fps.fps == 2.0


def test_similarity_data_is_frozen():
    data = SimilarityData.at_fps(np.ones((4, 2)), np.array([1, -1]), 2.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        data.fps = 3.0


def test_round_trip_keeps_the_encoder_and_the_crop(boiling, tmp_path):
    data = dataclasses.replace(boiling, encoder="openclip:ViT-B-32", roi=(0.1, 0.2, 0.9, 1.0))
    save_similarities(tmp_path / "s.npz", data)
    loaded = load_similarities(tmp_path / "s.npz")
    assert (loaded.encoder, loaded.roi) == ("openclip:ViT-B-32", (0.1, 0.2, 0.9, 1.0))


def test_one_prompt_and_an_fps_saved_as_a_list_of_one_are_read(tmp_path):
    path = tmp_path / "s.npz"
    np.savez(path, similarities=np.ones((3, 1)), polarity=[1], fps=[10.0], prompts=["boiling water"])
    loaded = load_similarities(path)
    assert (loaded.n_prompts, loaded.polarity.tolist(), loaded.fps, loaded.prompts) == (1, [1.0], 10.0,
                                                                                         ("boiling water",))


@pytest.mark.parametrize("field, value, message", [
    ("fps", np.array([]), "field 'fps' must be one real number, got shape (0,) of float64"),
    ("fps", np.array([1.0, 2.0]), "field 'fps' must be one real number, got shape (2,) of float64"),
    ("timestamps", np.zeros((5, 1)), "field 'timestamps' must be a list of real numbers, got shape (5, 1) of float64"),
    ("prompts", np.array([1.0, 2.0]), "field 'prompts' must be a list of strings, got shape (2,) of float64"),
    ("prompts", np.array([b"a", b"b"]), "field 'prompts' must be a list of strings, got shape (2,) of |S1"),
])
def test_fields_of_the_wrong_shape_or_kind_are_named(tmp_path, field, value, message):
    path = tmp_path / "bad.npz"
    np.savez(path, **{**GOOD, field: value})
    with pytest.raises(CookbotError) as raised:
        load_similarities(path)
    assert str(raised.value) == f"{path}: {message}"


def test_a_file_with_neither_matrix_nor_polarity_names_the_matrix(tmp_path):
    np.savez(tmp_path / "bad.npz", fps=10.0)
    with pytest.raises(CookbotError, match="missing field 'similarities'$"):
        load_similarities(tmp_path / "bad.npz")


def data(n_frames: int = 4, n_prompts: int = 2, **fields) -> SimilarityData:
    """Valid similarities of ``n_frames`` x ``n_prompts`` at 1 fps, with ``fields`` replaced."""
    base = SimilarityData.at_fps(np.zeros((n_frames, n_prompts)), np.resize([1, -1], n_prompts), 1.0)
    return dataclasses.replace(base, **fields)


@pytest.mark.parametrize("similarities", [np.ones(5), np.ones((5, 2, 1)), np.ones((1, 3)), np.ones((5, 0))],
                         ids=["a list", "three dimensions", "one frame", "no prompt"])
def test_validate_needs_a_matrix_of_two_frames_or_more_and_one_prompt_or_more(similarities):
    with pytest.raises(CookbotError, match="must be a T x N matrix with T >= 2, got shape"):
        data(similarities=similarities).validate()


def test_the_smallest_matrices_and_the_fps_bounds_are_accepted():
    assert data(2, 1).validate().n_frames == 2
    assert data(2, 3).validate().n_prompts == 3
    assert data(2, 300, prompts=tuple(f"p{i}" for i in range(300))).validate().n_prompts == 300
    for fps in (1e-4, 0.5, 1000.0):
        assert data(fps=fps, timestamps=np.arange(4) / fps).validate().fps == fps
    with pytest.raises(CookbotError, match="field 'fps' must be a frame rate from 0.0001 to 1000, got 0.0"):
        data(fps=0.0).validate()
    with pytest.raises(CookbotError, match="field 'fps' must be a frame rate from 0.0001 to 1000, got 1e-300"):
        data(fps=1e-300, timestamps=np.arange(4) * 1e300).validate()
    extremes = np.array([[1e6, -1e6], [0.0, 0.0]])  # the similarity bound itself is kept, as the fps's is
    assert data(2, 2, similarities=extremes).validate().similarities.tolist() == extremes.tolist()


def test_an_fps_that_disagrees_with_the_timestamps_is_refused():
    """Each was used for something else (the averaging window, the fit's seconds): a recognizer fitted at 1000 fps
    to frames a second apart put the change at 0.43 s. Within a microsecond they agree, as encode keeps them."""
    assert data(fps=1.0, timestamps=np.arange(4) + 5.0).validate().fps == 1.0  # a rate from any first frame
    assert data(fps=1.0, timestamps=np.arange(4) + np.array([0, 1e-7, 0, 0])).validate().fps == 1.0
    with pytest.raises(CookbotError, match=r"^s: field 'fps' \(1000\) disagrees with field 'timestamps' \(frames "
                                           r"0.001 s apart from 0 s\); give one, or both alike$"):
        data(fps=1000.0).validate("s")
    with pytest.raises(CookbotError, match="disagrees"):
        data(fps=1.0, timestamps=np.array([0.0, 1.0, 2.5, 3.0])).validate()
    with pytest.raises(CookbotError, match="disagrees"):  # a ROS clock's times: 1e-5 of 1.7e9 s is not 17000 s
        data(fps=1.0, timestamps=1.7e9 + np.array([0.0, 1.0, 2.0, 6.0])).validate()


@pytest.mark.parametrize("field, value, shown", [
    ("prompts", ("", "b"), "an empty text"),
    ("prompts", ("a\x1b[2J", "b"), "a control or invisible character ('a\\x1b[2J')"),
    ("prompts", ("a", "front\u200bleft"), "a control or invisible character ('front\\u200bleft')"),
    ("prompts", ("a\nb", "c"), "a control or invisible character ('a\\nb')"),
    ("prompts", ("a" * 1001, "b"), "a text of 1,001 characters (at most 1000)"),
    ("encoder", "openclip:x\x1b[2J", "a control or invisible character ('openclip:x\\x1b[2J')"),
    ("encoder", " ", "an empty text"),
])
def test_a_prompt_or_encoder_a_recognizer_file_could_not_keep_is_refused_before_any_work(field, value, shown):
    """calibrate wrote such a file, exit 0, printing the escapes raw, and cookbot then refused to read it."""
    with pytest.raises(CookbotError) as raised:
        data(**{field: value}).validate("s.npz")
    assert str(raised.value) == f"s.npz: field '{field}' holds {shown}; a recognizer file could not keep it"
    assert data(prompts=("a" * 1000, "b"), encoder="openclip:cookbot-sim").validate().prompts[0] == "a" * 1000
    with pytest.raises(CookbotError, match=r"holds a control or invisible character \('a{59}"):  # 1000 long
        data(prompts=("a" * 999 + "\x1b", "b")).validate()


def test_validate_names_the_first_frame_that_is_not_finite():
    s = np.zeros((5, 2))
    s[3, 1], s[4, 0] = np.nan, np.inf
    with pytest.raises(CookbotError, match=r"holds NaN or infinity \(first at frame 3\)$"):
        data(5, 2, similarities=s).validate()


@pytest.mark.parametrize("fields, message", [
    (dict(polarity=np.array([1])), "field 'polarity' must have one entry per prompt (2), got shape (1,)"),
    (dict(timestamps=np.arange(5.0)), "field 'timestamps' must have one entry per frame (4), got shape (5,)"),
    (dict(timestamps=np.array([0.0, 1.0, 1.0, 2.0])), "field 'timestamps' must be finite and strictly increasing"),
    (dict(prompts=("a", "b", "c")), "field 'prompts' must name each of the 2 prompts, got 3"),
    (dict(prompts=("a",)), "field 'prompts' must name each of the 2 prompts, got 1"),
])
def test_validate_names_what_does_not_match_the_matrix(fields, message):
    with pytest.raises(CookbotError) as raised:
        data(**fields).validate("s.npz")
    assert str(raised.value) == f"s.npz: {message}"
