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


@pytest.mark.parametrize("make", ["pipe", "folder", "broken link"])
def test_a_frame_that_is_not_a_file_is_refused_as_the_folder_opens(tmp_path, make):
    """A pipe named like a frame would block its read for ever; a folder or a broken link would fail the
    replay half way."""
    import os

    write_folder(cooking_frames(3), tmp_path / "rec", fps=10.0)
    odd = tmp_path / "rec" / "frame_000001.png"
    odd.unlink()
    {"pipe": os.mkfifo, "folder": os.mkdir, "broken link": lambda p: os.symlink(tmp_path / "gone.png", p)}[make](odd)
    with pytest.raises(CookbotError, match=r"frame_000001.png: not a file \(a folder, a pipe or a broken link\)"):
        open_recording(tmp_path / "rec")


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


@pytest.mark.parametrize("sidecar, message", [
    (b"file,timestamp\nframe_000000.png,0.0\nframe_000001.png,\xff\xfe\n", "frames.csv:3: not UTF-8 text"),
    (b"file,timestamp\nframe_000000.png,0.0\x00\n", "frames.csv:2: needs columns 'file' and 'timestamp'"),
    (b"file,timestamp\nframe_000000.png,nan\n", "frames.csv:2: timestamp 'nan' is not a finite number"),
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
