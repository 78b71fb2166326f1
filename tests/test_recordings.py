import contextlib
import os
import re
import threading
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from conftest import cooking_frames
from cookbot.errors import CookbotError
from cookbot.media import FolderWriter, checked_frames, open_recording, report_corrupt, write_folder


def test_folder_round_trip_with_timestamps_and_t_data(tmp_path):
    frames = cooking_frames(6)
    write_folder(frames, tmp_path / "rec", fps=10.0, t_data=0.4)
    recording = open_recording(tmp_path / "rec")
    read = list(checked_frames(recording))
    assert [f.timestamp for f in read] == pytest.approx([t for _, t in frames])
    assert recording.t_data == 0.4 and recording.length == 6
    assert np.array_equal(read[3].image(), frames[3][0])
    assert len({f.key for f in read}) == 6


def test_folder_without_sidecar_needs_a_frame_rate(tmp_path):
    write_folder(cooking_frames(3), tmp_path / "rec")
    (tmp_path / "rec" / "frames.csv").unlink()
    with pytest.raises(CookbotError, match="pass --fps"):
        open_recording(tmp_path / "rec")
    assert [f.timestamp for f in open_recording(tmp_path / "rec", fps=2.0).frames()] == [0.0, 0.5, 1.0]


def test_a_sidecar_saved_with_a_byte_order_mark_reads(tmp_path):
    write_folder(cooking_frames(2), tmp_path / "rec", fps=10.0)
    sidecar = tmp_path / "rec" / "frames.csv"
    sidecar.write_bytes(b"\xef\xbb\xbf" + sidecar.read_bytes())  # as a spreadsheet saves "CSV UTF-8"
    assert [f.timestamp for f in open_recording(tmp_path / "rec").frames()] == [0.0, 0.1]


def test_bad_sidecar_names_file_and_line(tmp_path):
    write_folder(cooking_frames(3), tmp_path / "rec")
    (tmp_path / "rec" / "frames.csv").write_text("file,timestamp\nframe_000000.png,0\nframe_000001.png,soon\n")
    with pytest.raises(CookbotError, match=r"frames.csv:3: needs columns"):
        open_recording(tmp_path / "rec")


def test_frames_without_timestamps_are_named_and_a_cut_off_tail_is_said_to_be_one(tmp_path):
    """A recording killed while it was written has its last frames on disk but not yet in frames.csv: the
    error says it looks cut off. One frame missing in the middle is named alone."""
    write_folder(cooking_frames(5), tmp_path / "rec", fps=10.0)
    sidecar = tmp_path / "rec" / "frames.csv"
    rows = sidecar.read_text().splitlines()
    sidecar.write_text("\n".join(rows[:3]) + "\n")  # the header and two of the five frames
    with pytest.raises(CookbotError, match=r"frames.csv: no timestamp for frame file 'frame_000002.png' nor the 2 "
                                           r"after it, the last: was the recording cut off while it was written\? "
                                           r"Record it again$"):
        open_recording(tmp_path / "rec")
    sidecar.write_text("\n".join(rows[:5]) + "\n")
    with pytest.raises(CookbotError, match=r"'frame_000004.png', the last: was the recording cut off"):
        open_recording(tmp_path / "rec")
    sidecar.write_text("\n".join(rows[:2] + rows[3:]) + "\n")
    with pytest.raises(CookbotError, match=r"frames.csv: no timestamp for frame file 'frame_000001.png'$"):
        open_recording(tmp_path / "rec")


def test_a_recording_being_written_lists_each_frame_saved_so_far(tmp_path):
    """frames.csv is on disk row by row, not held in a buffer until the recording closes: a recording killed
    while it is written has a timestamp for every frame it saved."""
    writer = FolderWriter(tmp_path / "rec")
    for index, (image, stamp) in enumerate(cooking_frames(3)):
        writer.add(image, stamp)
        rows = (tmp_path / "rec" / "frames.csv").read_text().splitlines()
        written = [f"frame_{i:06d}.png,{stamp!r}" for i, (_, stamp) in enumerate(cooking_frames(3))]
        assert rows[1:] == written[:index + 1]
    writer.close(fps=10.0)


def test_empty_and_missing_recordings_are_errors(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(CookbotError, match="holds no frames"):
        list(checked_frames(open_recording(tmp_path / "empty", fps=10)))
    with pytest.raises(CookbotError, match="no such recording"):
        open_recording(tmp_path / "absent")


def test_corrupt_frame_is_reported_by_index_then_skipped_or_refused(tmp_path, capsys):
    write_folder(cooking_frames(4), tmp_path / "rec", fps=10.0)
    (tmp_path / "rec" / "frame_000002.png").write_bytes(b"\x89PNG broken")
    recording = open_recording(tmp_path / "rec")
    broken = [f for f in recording.frames() if f.image() is None]
    assert [f.index for f in broken] == [2]
    report_corrupt(recording, broken[0], "skip")
    assert "frame 2" in capsys.readouterr().err
    with pytest.raises(CookbotError, match="frame 2 .* does not decode"):
        report_corrupt(recording, broken[0], "fail")


def test_a_skipped_frame_of_an_image_folder_is_named_by_its_file(tmp_path, capsys):
    """Its index counts the folder's image files, so it does not say which file to look at where one is missing:
    here frame 1 is frame_000002.png."""
    write_folder(cooking_frames(4), tmp_path / "rec", fps=10.0)
    (tmp_path / "rec" / "frames.csv").unlink()  # timed by the frame rate alone
    (tmp_path / "rec" / "frame_000001.png").unlink()
    file = tmp_path / "rec" / "frame_000002.png"
    file.write_bytes(b"\x89PNG broken")
    recording = open_recording(tmp_path / "rec")
    (broken,) = [f for f in checked_frames(recording) if f.image() is None]
    report_corrupt(recording, broken, "skip")
    assert capsys.readouterr().err == f"cookbot: warning: {file}: frame 1 (t = 0.100 s) does not decode; skipped\n"
    with pytest.raises(CookbotError, match=rf"^{re.escape(str(file))}: frame 1 \(t = 0.100 s\) does not decode "):
        report_corrupt(recording, broken, "fail")


class _MeanColour:
    """An encoder with no model to load: an image's embedding is its mean colour, enough to see which frames
    were encoded."""

    id = "test:mean-colour"

    def embed_images(self, images: list[np.ndarray]) -> np.ndarray:
        vectors = np.array([image.reshape(-1, 3).mean(axis=0) + 1.0 for image in images], np.float32)
        return vectors / np.linalg.norm(vectors, axis=1, keepdims=True)


def test_a_video_cut_short_is_a_corrupt_recording(tmp_path, capsys):
    """OpenCV just stops at the first frame it cannot read: a video cut to 60 % was encoded as its first third,
    with no word, and --on-corrupt fail changed nothing."""
    cv2 = pytest.importorskip("cv2")
    from cookbot.perception.encoding import embed_recording

    writer = cv2.VideoWriter(str(tmp_path / "whole.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 10.0, (64, 64))
    for image, _ in cooking_frames(30, size=64):
        writer.write(cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
    writer.release()
    whole = (tmp_path / "whole.avi").read_bytes()
    (tmp_path / "cut.avi").write_bytes(whole[:len(whole) * 6 // 10])
    assert len(embed_recording(open_recording(tmp_path / "whole.avi"), _MeanColour(), on_corrupt="fail")[0]) == 30
    cut = open_recording(tmp_path / "cut.avi")
    assert cut.length == 30  # what the container declares
    stamps, _ = embed_recording(cut, _MeanColour())
    assert 0 < len(stamps) < 30
    assert capsys.readouterr().err == (f"cookbot: warning: {tmp_path / 'cut.avi'}: only {len(stamps)} of its 30 "
                                       f"frames could be read; the rest do not decode; skipped\n")
    with pytest.raises(CookbotError, match=rf"^{re.escape(str(tmp_path / 'cut.avi'))}: only {len(stamps)} of its "
                                           rf"30 frames could be read; the rest do not decode \(use --on-corrupt "
                                           rf"skip to leave such frames out\)$"):
        embed_recording(cut, _MeanColour(), on_corrupt="fail")


def test_timestamps_must_increase(tmp_path):
    """A folder's frames.csv is refused as it is opened (a replay would otherwise fail half way); a bag's
    stamps, known only as its frames are read, then."""
    frames = [(img, t) for img, t in zip([f for f, _ in cooking_frames(3)], [0.0, 0.2, 0.1])]
    write_folder(frames, tmp_path / "rec")
    with pytest.raises(CookbotError, match=r"frames.csv: frame 'frame_000002.png' at 0.1 s is not later than "
                                           r"'frame_000001.png' before it at 0.2 s"):
        open_recording(tmp_path / "rec")
    pytest.importorskip("rosbags")
    _write_bag(tmp_path / "bag", [(image, t) for (image, _), t in zip(frames, [0.0, 0.2, 0.2])])
    with pytest.raises(CookbotError, match="frame 2 is not later"):
        list(checked_frames(open_recording(tmp_path / "bag")))


_NOT_FILES = {"pipe": ("a pipe, socket or device", os.mkfifo), "folder": ("a folder", os.mkdir),
              "broken link": ("a broken link", lambda path: os.symlink(path.with_name("gone"), path))}


@pytest.mark.parametrize("make", _NOT_FILES)
def test_a_frame_that_is_not_a_file_is_refused_as_the_folder_opens(tmp_path, make):
    """A pipe named like a frame would block its read for ever; a folder or a broken link would fail the
    replay half way."""
    write_folder(cooking_frames(3), tmp_path / "rec", fps=10.0)
    odd = tmp_path / "rec" / "frame_000001.png"
    odd.unlink()
    kind, build = _NOT_FILES[make]
    build(odd)
    with pytest.raises(CookbotError, match=rf"frame_000001.png: not a file \({kind}\); a recording's frames are "
                                           rf"image files$"):
        open_recording(tmp_path / "rec")


@pytest.mark.parametrize("make", _NOT_FILES)
def test_a_frames_csv_that_is_not_a_file_is_refused_not_passed_over(tmp_path, make):
    """It was ignored, and the frame rate in meta.yaml timed the frames instead of the timestamps meant."""
    write_folder(cooking_frames(3), tmp_path / "rec", fps=10.0)
    sidecar = tmp_path / "rec" / "frames.csv"
    sidecar.unlink()
    kind, build = _NOT_FILES[make]
    build(sidecar)
    with pytest.raises(CookbotError, match=rf"^{re.escape(str(sidecar))}: not a file \({kind}\); "):
        open_recording(tmp_path / "rec")


def _raised_in_time(call: Callable[[], object], pipe: Path, seconds: float = 10.0) -> BaseException | None:
    """What ``call`` raises, or None. A call still waiting on ``pipe`` after ``seconds`` fails the test rather than
    hang the run: the pipe is opened and closed for writing, so that the open waiting for a writer returns (and
    frees what it holds: OpenCV holds a lock every later video open waits for)."""
    raised: list[BaseException] = []

    def attempt() -> None:
        try:
            call()
        except BaseException as err:
            raised.append(err)

    thread = threading.Thread(target=attempt, daemon=True)
    thread.start()
    thread.join(seconds)
    if thread.is_alive():
        with contextlib.suppress(OSError):  # no reader has it open: the call waits on something else
            os.close(os.open(pipe, os.O_WRONLY | os.O_NONBLOCK))
        thread.join(seconds)
        pytest.fail(f"still waiting on {pipe} after {seconds} s")
    return raised[0] if raised else None


@pytest.mark.parametrize("storage", ["video", "sqlite3", "mcap"])
def test_a_pipe_as_a_video_or_a_bags_storage_file_is_refused_at_once(tmp_path, storage):
    """OpenCV's and SQLite's opens of a pipe wait for a writer: encode hung for ever."""
    if storage == "video":
        pipe = tmp_path / "clip.mp4"
    else:
        pytest.importorskip("rosbags")
        _write_bag(tmp_path / "bag", cooking_frames(2), storage=storage)
        (pipe,) = (tmp_path / "bag").glob(f"*.{storage.replace('sqlite3', 'db3')}")
        pipe.unlink()
    os.mkfifo(pipe)
    error = _raised_in_time(lambda: open_recording(pipe if storage == "video" else tmp_path / "bag"), pipe)
    assert isinstance(error, CookbotError)
    assert str(error) == f"{pipe}: not a file (a pipe, socket or device); " + (
        "a video is a file" if storage == "video" else "a rosbag2's storage files are files")


def test_video(tmp_path):
    cv2 = pytest.importorskip("cv2")
    frames = cooking_frames(12, size=64)
    writer = cv2.VideoWriter(str(tmp_path / "clip.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 5.0, (64, 64))
    for image, _ in frames:
        writer.write(cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
    writer.release()
    (tmp_path / "clip.meta.yaml").write_text("t_data: 1.8\n")
    recording = open_recording(tmp_path / "clip.avi")
    read = list(checked_frames(recording))
    assert len(read) == 12 and recording.fps == 5.0 and recording.t_data == 1.8
    assert [f.timestamp for f in read] == pytest.approx([i / 5.0 for i in range(12)])
    assert np.abs(read[-1].image().astype(int) - frames[-1][0]).mean() < 12  # JPEG, so close, not equal


def _write_bag(path, frames, topics=("/head_camera/image",), storage="sqlite3"):
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    typestore = get_typestore(Stores.ROS2_HUMBLE)
    Image = typestore.types["sensor_msgs/msg/Image"]
    Compressed = typestore.types["sensor_msgs/msg/CompressedImage"]
    Header = typestore.types["std_msgs/msg/Header"]
    Time = typestore.types["builtin_interfaces/msg/Time"]
    import cv2

    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer(path, version=8, storage_plugin=plugin) as writer:
        for topic in topics:
            compressed = topic.endswith("compressed")
            msgtype = "sensor_msgs/msg/CompressedImage" if compressed else "sensor_msgs/msg/Image"
            connection = writer.add_connection(topic, msgtype, typestore=typestore)
            for image, stamp in frames:
                stamp = stamp + 100.0
                header = Header(stamp=Time(sec=int(stamp), nanosec=int(round((stamp % 1) * 1e9))), frame_id="cam")
                if compressed:
                    ok, data = cv2.imencode(".png", cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
                    message = Compressed(header=header, format="png", data=data.ravel())
                else:
                    h, w, _ = image.shape
                    message = Image(header=header, height=h, width=w, encoding="rgb8", is_bigendian=0,
                                    step=w * 3, data=image.ravel())
                writer.write(connection, int(stamp * 1e9), typestore.serialize_cdr(message, msgtype))


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_rosbag2_raw_and_compressed_images(tmp_path, storage):
    pytest.importorskip("rosbags")
    frames = cooking_frames(5)
    _write_bag(tmp_path / "bag", frames, ("/cam/image", "/cam/image/compressed"), storage)
    with pytest.raises(CookbotError, match="choose the camera topic with --topic"):
        open_recording(tmp_path / "bag")
    with pytest.raises(CookbotError, match="no sensor_msgs Image or CompressedImage topic '/nope'"):
        open_recording(tmp_path / "bag", topic="/nope")
    for topic in ("/cam/image", "/cam/image/compressed"):
        read = list(checked_frames(open_recording(tmp_path / "bag", topic=topic)))
        assert [f.timestamp for f in read] == pytest.approx([t + 100.0 for _, t in frames])
        assert all(np.array_equal(f.image(), image) for f, (image, _) in zip(read, frames))


def _make_pre_iron(bag):
    """Turn a bag written as format 8 into the form ROS 2 Humble and older wrote (issue 19):
    metadata format 5 and a sqlite3 schema 3, with no message type definitions stored."""
    import sqlite3

    import yaml

    (db,) = bag.glob("*.db3")
    with sqlite3.connect(db) as connection:
        connection.execute("DROP TABLE message_definitions")
        connection.execute("ALTER TABLE topics DROP COLUMN type_description_hash")
        connection.execute("DROP TABLE metadata")
        connection.execute("UPDATE schema SET schema_version = 3")
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())
    info = meta["rosbag2_bagfile_information"]
    info["version"] = 5
    for key in ("custom_data", "ros_distro"):
        info.pop(key)
    for topic in info["topics_with_message_count"]:
        topic["topic_metadata"].pop("type_description_hash")
    (bag / "metadata.yaml").write_text(yaml.safe_dump(meta))


def test_a_bag_from_before_iron_is_read_with_the_distributions_definitions(tmp_path):
    pytest.importorskip("rosbags")
    from rosbags.highlevel import AnyReader

    frames = cooking_frames(4)
    _write_bag(tmp_path / "bag", frames, ("/cam/image",))
    _make_pre_iron(tmp_path / "bag")
    with pytest.raises(Exception, match="no type definitions"), AnyReader([tmp_path / "bag"]):
        pass  # what the plain high-level reader says of such a bag
    for distro in ("humble", "foxy", "jazzy"):
        read = list(checked_frames(open_recording(tmp_path / "bag", ros_distro=distro)))
        assert all(np.array_equal(f.image(), image) for f, (image, _) in zip(read, frames)) and len(read) == 4
    with pytest.raises(CookbotError, match="unknown ROS 2 distribution 'rolling2'"):
        open_recording(tmp_path / "bag", ros_distro="rolling2")


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_a_topic_whose_type_does_not_parse_does_not_stop_the_camera_being_read(tmp_path, storage):
    pytest.importorskip("rosbags")
    from rosbags.highlevel import AnyReader
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    typestore = get_typestore(Stores.ROS2_JAZZY)
    Image, Header = typestore.types["sensor_msgs/msg/Image"], typestore.types["std_msgs/msg/Header"]
    Time = typestore.types["builtin_interfaces/msg/Time"]
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer(tmp_path / "bag", version=8, storage_plugin=plugin) as writer:
        # A Jazzy service-event topic whose type definition does not parse, beside the camera.
        events = writer.add_connection("/x/_service_event", "odd_msgs/srv/Weird_Event",
                                       msgdef="this is ;; not a message definition {", rihs01="RIHS01_" + "0" * 64)
        writer.write(events, 1, b"\x00\x01\x00\x00")
        camera = writer.add_connection("/cam", "sensor_msgs/msg/Image", typestore=typestore)
        for k, (image, _) in enumerate(cooking_frames(3)):
            message = Image(header=Header(stamp=Time(sec=k + 1, nanosec=0), frame_id="c"), height=image.shape[0],
                            width=image.shape[1], encoding="rgb8", is_bigendian=0, step=image.shape[1] * 3,
                            data=image.ravel())
            writer.write(camera, (k + 1) * 10 ** 9, typestore.serialize_cdr(message, "sensor_msgs/msg/Image"))
    with pytest.raises(Exception), AnyReader([tmp_path / "bag"]):
        pass  # the plain high-level reader refuses the whole bag
    read = list(checked_frames(open_recording(tmp_path / "bag")))
    assert [f.timestamp for f in read] == [1.0, 2.0, 3.0] and read[2].image().shape == (48, 48, 3)
    with pytest.raises(CookbotError, match=r"no sensor_msgs Image or CompressedImage topic '/nope' \(topics: "
                                           r"/cam \(sensor_msgs/msg/Image\), /x/_service_event "
                                           r"\(odd_msgs/srv/Weird_Event\)\)"):
        open_recording(tmp_path / "bag", topic="/nope")


def test_a_bag_without_images_names_the_topics_it_holds(tmp_path):
    pytest.importorskip("rosbags")
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    typestore = get_typestore(Stores.ROS2_HUMBLE)
    String = typestore.types["std_msgs/msg/String"]
    with Writer(tmp_path / "bag", version=8) as writer:
        for k in range(8):
            connection = writer.add_connection(f"/chatter{k}", "std_msgs/msg/String", typestore=typestore)
            writer.write(connection, k + 1, typestore.serialize_cdr(String(data="hi"), "std_msgs/msg/String"))
    with pytest.raises(CookbotError, match=r"holds no sensor_msgs Image or CompressedImage topic \(topics: "
                                           r"/chatter0 \(std_msgs/msg/String\), .* and 2 more\)$"):
        open_recording(tmp_path / "bag")
    with Writer(tmp_path / "hostile", version=8) as writer:  # a bag can name a topic with anything
        connection = writer.add_connection("/a\x1b[2J", "std_msgs/msg/String", typestore=typestore)
        writer.write(connection, 1, typestore.serialize_cdr(String(data="hi"), "std_msgs/msg/String"))
    with pytest.raises(CookbotError) as raised:
        open_recording(tmp_path / "hostile", topic="/b\u200b")
    assert str(raised.value).endswith("topic '/b\\u200b' (topics: /a\\x1b[2J (std_msgs/msg/String))")


def test_an_image_with_rows_shorter_than_its_width_is_a_corrupt_frame(tmp_path):
    pytest.importorskip("rosbags")
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    typestore = get_typestore(Stores.ROS2_HUMBLE)
    Image, Header = typestore.types["sensor_msgs/msg/Image"], typestore.types["std_msgs/msg/Header"]
    Time = typestore.types["builtin_interfaces/msg/Time"]
    with Writer(tmp_path / "bag", version=8) as writer:
        connection = writer.add_connection("/cam", "sensor_msgs/msg/Image", typestore=typestore)
        for k, step in enumerate((30, 5)):  # a good 10 x 10 rgb8 frame, then one with step 5 < 30
            message = Image(header=Header(stamp=Time(sec=k + 1, nanosec=0), frame_id="c"), height=10, width=10,
                            encoding="rgb8", is_bigendian=0, step=step, data=np.zeros(10 * step, np.uint8))
            writer.write(connection, (k + 1) * 10 ** 9, typestore.serialize_cdr(message, "sensor_msgs/msg/Image"))
    good, bad = checked_frames(open_recording(tmp_path / "bag"))
    assert good.image().shape == (10, 10, 3) and bad.image() is None


def _write_camera_bag(path, storage="sqlite3", definition=None, damage=None):
    """A bag of three 8 x 8 rgb8 frames stamped 101, 102, 103 s and written at bag times 1, 2, 3 s; ``definition``:
    the one stored for sensor_msgs/msg/Image (and the messages serialized to match); ``damage``: what becomes of
    the second message's bytes."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    typestore = get_typestore(Stores.ROS2_HUMBLE if definition is None else Stores.EMPTY)
    if definition is not None:
        typestore.register(get_types_from_msg(definition, "sensor_msgs/msg/Image"))
    Image = typestore.types["sensor_msgs/msg/Image"]
    fields = {"header": lambda k: typestore.types["std_msgs/msg/Header"](
                  stamp=typestore.types["builtin_interfaces/msg/Time"](sec=k + 101, nanosec=0), frame_id="c"),
              "height": lambda k: 8, "width": lambda k: 8, "encoding": lambda k: "rgb8", "is_bigendian": lambda k: 0,
              "step": lambda k: 24, "data": lambda k: np.full(8 * 24, k * 50, np.uint8)}
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer(path, version=8, storage_plugin=plugin) as writer:
        stored = {"typestore": typestore} if definition is None else {"msgdef": definition,
                                                                      "rihs01": "RIHS01_" + "0" * 64}
        connection = writer.add_connection("/cam", "sensor_msgs/msg/Image", **stored)
        for k in range(3):
            message = Image(**{name: make(k) for name, make in fields.items() if name in Image.__dataclass_fields__})
            raw = typestore.serialize_cdr(message, "sensor_msgs/msg/Image")
            writer.write(connection, (k + 1) * 10 ** 9, damage(raw) if damage and k == 1 else raw)


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
@pytest.mark.parametrize("damage", [lambda raw: raw[:20], lambda raw: b"\x00\x01\x00\x00" + b"\xff" * 64],
                         ids=["cut short", "garbage"])
def test_a_bag_message_that_does_not_deserialize_is_a_frame_that_does_not_decode(tmp_path, capsys, storage, damage):
    """It was a SerdeError traceback, and stopped a replay naming neither the bag nor the frame. It is dated by its
    bag time, moved as far as the message before it was from its own: here the stamps are 100 s later."""
    pytest.importorskip("rosbags")
    _write_camera_bag(tmp_path / "bag", storage, damage=damage)
    recording = open_recording(tmp_path / "bag")
    frames = list(checked_frames(recording))
    assert [f.timestamp for f in frames] == [101.0, 102.0, 103.0]
    assert [f.image() is None for f in frames] == [False, True, False] and frames[2].image()[0, 0, 0] == 100
    report_corrupt(recording, frames[1], "skip")
    bag = tmp_path / "bag"
    assert capsys.readouterr().err == f"cookbot: warning: {bag}: frame 1 (t = 102.000 s) does not decode; skipped\n"
    with pytest.raises(CookbotError, match=rf"^{re.escape(str(bag))}: frame 1 \(t = 102.000 s\) does not decode "):
        report_corrupt(recording, frames[1], "fail")


_SEPARATOR = "=" * 80 + "\n"


@pytest.mark.parametrize("definition", [
    "uint8[] data\n",
    "std_msgs/Header header\nuint8[] data\n" + _SEPARATOR + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\n"
    "string frame_id\n" + _SEPARATOR + "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n",
], ids=["no header", "no encoding, width or height"])
def test_a_bag_message_without_the_fields_cookbot_reads_is_a_frame_that_does_not_decode(tmp_path, definition):
    """A bag's own definition of sensor_msgs/msg/Image that lacks them gave an AttributeError traceback; a message
    without a header is dated by its bag time."""
    pytest.importorskip("rosbags")
    _write_camera_bag(tmp_path / "bag", definition=definition)
    frames = list(checked_frames(open_recording(tmp_path / "bag")))
    assert [f.image() for f in frames] == [None] * 3
    assert [f.timestamp for f in frames] == ([1.0, 2.0, 3.0] if "header" not in definition else [101.0, 102.0, 103.0])


def test_the_commands_default_distribution_is_the_readers():
    from cookbot.cli import build_parser
    from cookbot.media import DEFAULT_ROS_DISTRO

    args = build_parser().parse_args(["encode", "r", "--prompts", "p.yaml", "--encoder", "e", "--out", "o.npz"])
    assert args.ros_distro == DEFAULT_ROS_DISTRO


def test_an_image_bomb_is_a_frame_that_does_not_decode(tmp_path):
    # A 20000 x 20000 black PNG is 1 MB on disk and 1.2 GB decoded (F-25).
    import zlib

    from cookbot.media import MAX_PIXELS, decode_image

    def chunk(kind: bytes, body: bytes) -> bytes:
        return len(body).to_bytes(4, "big") + kind + body + zlib.crc32(kind + body).to_bytes(4, "big")

    side = 20000
    assert side * side > MAX_PIXELS
    rows = zlib.compress(b"\x00" * (side + 1) * 1000)  # 1000 rows suffice: the header alone says 20000
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", side.to_bytes(4, "big") * 2 + bytes([8, 0, 0, 0, 0]))
           + chunk(b"IDAT", rows) + chunk(b"IEND", b""))
    assert decode_image(png) is None


def test_a_frame_over_the_pixel_limit_but_under_pillows_is_refused_too():
    import io

    from PIL import Image

    from cookbot.media import decode_image

    buffer = io.BytesIO()
    Image.new("L", (5000, 4000)).save(buffer, format="PNG")  # 20 M pixels: Pillow would decode it
    assert decode_image(buffer.getvalue()) is None


def test_a_frame_that_is_a_strip_no_camera_gives_does_not_decode(tmp_path):
    """A 96-byte 1 x 4096 PNG passed the pixel limit, and the encoder, scaling its short side to the model's size,
    tried to allocate 12 GiB; a raw bag image and a video of such frames the same. 8 to 1 is still a frame."""
    import io
    from types import SimpleNamespace

    import cv2
    from PIL import Image

    from cookbot.media import camera_shaped, decode_image, image_from_message

    def png(width: int, height: int) -> bytes:
        buffer = io.BytesIO()
        Image.new("RGB", (width, height)).save(buffer, format="PNG")
        return buffer.getvalue()

    assert decode_image(png(1, 4096)) is None and decode_image(png(4096, 1)) is None and decode_image(png(9, 1)) is None
    assert decode_image(png(8, 1)).shape == (1, 8, 3) and decode_image(png(64, 512)).shape == (512, 64, 3)
    assert not camera_shaped(0, 0) and not camera_shaped(4097, 4096) and camera_shaped(4096, 4096)
    raw = SimpleNamespace(encoding="rgb8", width=1, height=4096, step=3, data=bytes(3 * 4096))
    assert image_from_message(raw) is None
    assert image_from_message(SimpleNamespace(**{**vars(raw), "height": 8})).shape == (8, 1, 3)
    strip = tmp_path / "strip.avi"
    writer = cv2.VideoWriter(str(strip), cv2.VideoWriter_fourcc(*"MJPG"), 10.0, (16, 256))
    for _ in range(3):
        writer.write(np.zeros((256, 16, 3), np.uint8))
    writer.release()
    with pytest.raises(CookbotError, match=r"strip.avi: its frames are 16 x 256 pixels, which no camera gives "
                                           r"\(at most 16,777,216 pixels, the long side at most 8 times the short\)"):
        open_recording(strip)


@pytest.mark.parametrize("sidecar, message", [
    (b"file,timestamp\nframe_000000.png,0.0\nframe_000001.png,\xff\xfe\n", "frames.csv:3: not UTF-8 text"),
    (b"file,timestamp\nframe_000000.png,0.0\x00\n", "frames.csv:2: needs columns 'file' and 'timestamp'"),
    (b"file,timestamp\nframe_000000.png,nan\n", "frames.csv:2: timestamp 'nan' is not a finite number"),
    (b"file,timestamp\nframe_000000.png,0\nframe_000001.png,1_0\n",  # float() reads it as 10, YAML does not
     r"frames.csv:3: timestamp '1_0' is not a number of seconds \(a number is written in the digits 0 to 9, "
     r"without '_'\)$"),
    ("file,timestamp\nframe_000000.png,\u0660\nframe_000001.png,\u0661\n".encode(),  # Arabic-Indic 0 and 1
     "frames.csv:2: timestamp '\u0660' is not a number of seconds"),
    (b"file,timestamp\nframe_000000.png,0.0\nframe_000001.png," + b"1" * 200_000 + b"\n",
     r"frames.csv:3: not a CSV row \(field larger than field limit"),
])
def test_a_broken_sidecar_is_one_error_naming_its_line(tmp_path, sidecar, message):
    write_folder(cooking_frames(2), tmp_path / "rec", fps=10.0)
    (tmp_path / "rec" / "frames.csv").write_bytes(sidecar)
    with pytest.raises(CookbotError, match=message):
        open_recording(tmp_path / "rec")


def test_a_bag_file_without_its_folders_metadata_says_so(tmp_path):
    (tmp_path / "fake.db3").write_bytes(b"not a database")
    with pytest.raises(CookbotError, match=r"fake.db3: not a readable rosbag2 \(a .db3 file is read from its bag "
                                           r"folder, which must hold the bag's metadata.yaml\)"):
        open_recording(tmp_path / "fake.db3")


def test_a_recordings_own_fields_keep_number_keys(tmp_path):
    """meta.yaml's other fields are kept as their writer left them, a map of labels by frame number too (a key
    that is null or true is refused, as in every file)."""
    write_folder(cooking_frames(3), tmp_path / "rec", fps=10.0, t_data=0.1)
    meta = tmp_path / "rec" / "meta.yaml"
    meta.write_text(meta.read_text() + "labels: {0: cold, 2: boiling}\n")
    assert open_recording(tmp_path / "rec").t_data == 0.1
