import numpy as np
import pytest

from conftest import cooking_frames
from cookbot.errors import CookbotError
from cookbot.media import checked_frames, open_recording, report_corrupt, write_folder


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


def test_bad_sidecar_names_file_and_line(tmp_path):
    write_folder(cooking_frames(3), tmp_path / "rec")
    (tmp_path / "rec" / "frames.csv").write_text("file,timestamp\nframe_000000.png,0\nframe_000001.png,soon\n")
    with pytest.raises(CookbotError, match=r"frames.csv:3: needs columns"):
        open_recording(tmp_path / "rec")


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
    write_folder([(img, t) for img, t in zip([f for f, _ in cooking_frames(3)], [0.0, 0.2, 0.1])], tmp_path / "rec")
    with pytest.raises(CookbotError, match="frame 2 is not later"):
        list(checked_frames(open_recording(tmp_path / "rec")))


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
