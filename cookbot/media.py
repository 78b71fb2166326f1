"""Media I/O, shared by perception and the backends: the frames of one state change from a folder,
a video or a ROS 2 bag, and the folder writer.

Every reader yields `RecordedFrame` objects in time order. A frame carries a
``key`` computed from its stored bytes, so the embedding cache can answer
without decoding the image; the pixels are decoded only when asked for.
The folder form (images + ``frames.csv`` + ``meta.yaml``) is also what
cookbot writes, with the annotated end of the change, ``t_data``, in
``meta.yaml``.
"""

from __future__ import annotations

import csv
import hashlib
import io
import math
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from pydantic import ConfigDict

from cookbot.errors import CookbotError
from cookbot.files import check_is_file, check_reachable
from cookbot.limits import MAX_FPS, MIN_FPS, FrameRate, Strict, a_number_to_python_only, printable
from cookbot.yamlsource import SourceErrors, read_document, validated

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp")
#: The most pixels a frame may have (4096 x 4096): a small file that decodes to more is a bomb.
MAX_PIXELS = 4096 * 4096
#: The most a frame's long side may be of its short side: no camera's frame is a strip, and an encoder that
#: scales the short side to its 224 pixels would make a 1 x 4096 strip 917,504 pixels long (12 GiB of work).
MAX_ASPECT = 8


def camera_shaped(width: int, height: int) -> bool:
    """Whether a frame of ``width`` x ``height`` pixels is one a camera gives: not empty, at most `MAX_PIXELS`
    and no longer than `MAX_ASPECT` times its short side."""
    return 0 < min(width, height) and width * height <= MAX_PIXELS and max(width, height) <= MAX_ASPECT * min(
        width, height)
VIDEO_SUFFIXES = (".mp4", ".avi", ".mov", ".mkv", ".webm")
BAG_SUFFIXES = (".mcap", ".db3")


@dataclass
class RecordedFrame:
    """One camera frame: its time, a key naming its content, and its pixels on demand."""

    index: int
    timestamp: float
    key: str
    _decode: Callable[[], np.ndarray | None] = field(repr=False)
    file: Path | None = None  # where the frame is a file of its own (an image folder's): what a warning names

    def image(self) -> np.ndarray | None:
        """HxWx3 uint8 RGB, or None when the stored bytes do not decode."""
        return self._decode()


def content_key(*parts: bytes) -> str:
    digest = hashlib.blake2b(digest_size=16)
    for part in parts:
        digest.update(part)
    return digest.hexdigest()


@dataclass
class Recording:
    """A readable recording; iterate `frames()` as often as needed."""

    path: Path
    kind: str
    reader: Callable[[], Iterator[RecordedFrame]] = field(repr=False)
    t_data: float | None = None
    fps: float | None = None
    length: int | None = None  # number of frames, where the container says so

    @property
    def name(self) -> str:
        return self.path.stem if self.path.is_file() else self.path.name

    def frames(self) -> Iterator[RecordedFrame]:
        return self.reader()


def decode_image(data: bytes) -> np.ndarray | None:
    """Encoded image bytes (PNG, JPEG, ...) to RGB, or None if they do not decode.

    Pillow (which matplotlib, a core dependency, brings) reads them, so
    recording folders need none of the optional extras.
    """
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(io.BytesIO(data)) as image:  # reads the header only
            if not camera_shaped(image.width, image.height):
                return None  # a decompression bomb, or no camera frame cookbot can use
            return np.asarray(image.convert("RGB"))
    except (UnidentifiedImageError, Image.DecompressionBombError, OSError, SyntaxError, ValueError):
        return None  # not an image, cut short, or one Pillow itself calls a bomb


def meta_path(path: Path) -> Path:
    """Where a recording's annotations live: ``meta.yaml`` in a folder (or bag folder),
    ``NAME.meta.yaml`` beside a single file (``clip.mp4`` -> ``clip.meta.yaml``)."""
    return path / "meta.yaml" if path.is_dir() else path.with_name(path.stem + ".meta.yaml")


class Annotations(Strict):
    """A recording's ``meta.yaml``: the frame rate and ``t_data``, plus whatever its writer recorded."""

    model_config = ConfigDict(extra="allow")

    fps: FrameRate | None = None
    t_data: float | None = None


def _read_meta(recording_path: Path) -> Annotations:
    meta_file = meta_path(recording_path)
    if not meta_file.exists():
        return Annotations()
    document = read_document(meta_file, "recording annotations")
    if document.data is None:
        return Annotations()
    if not isinstance(document.data, dict):
        document.problem((), "annotations are a mapping (fps, t_data, ...)")
        raise SourceErrors(document.problems)
    return validated(document, Annotations)


def _folder_timestamps(folder: Path, files: list[Path], fps: float | None) -> list[float]:
    sidecar = folder / "frames.csv"
    check_is_file(sidecar, "a recording's frames.csv is a CSV file of the frames' timestamps")
    if sidecar.is_file():
        data = sidecar.read_bytes()
        try:
            text = data.decode("utf-8-sig")  # a spreadsheet's byte order mark is not part of the header
        except UnicodeDecodeError as err:
            line = data.count(b"\n", 0, err.start) + 1
            raise CookbotError(f"{sidecar}:{line}: not UTF-8 text") from None
        stamps: dict[str, float] = {}
        line = 1  # the header's; a row's read
        try:
            for line, row in enumerate(csv.DictReader(io.StringIO(text, newline="")), start=2):
                if a_number_to_python_only(row.get("timestamp")):  # float() reads '1_0' as 10, as YAML does not
                    raise CookbotError(f"{sidecar}:{line}: timestamp '{row['timestamp']}' is not a number of "
                                       f"seconds (a number is written in the digits 0 to 9, without '_')")
                try:
                    stamps[row["file"]] = float(row["timestamp"])
                except (KeyError, TypeError, ValueError):
                    raise CookbotError(f"{sidecar}:{line}: needs columns 'file' and 'timestamp' (seconds)") from None
                if not math.isfinite(stamps[row["file"]]):
                    raise CookbotError(f"{sidecar}:{line}: timestamp '{row['timestamp']}' is not a finite number "
                                       f"of seconds")
        except csv.Error as err:  # a field past the csv module's limit, and the like
            raise CookbotError(f"{sidecar}:{line + 1}: not a CSV row ({err})") from None
        missing = [f.name for f in files if f.name not in stamps]
        if missing:
            after = f" nor the {len(missing) - 1} after it" if len(missing) > 1 else ""
            cut_off = missing == [f.name for f in files[len(files) - len(missing):]]  # the last frames only
            raise CookbotError(f"{sidecar}: no timestamp for frame file '{missing[0]}'" + (
                f"{after}, the last: was the recording cut off while it was written? Record it again"
                if cut_off else ""))
        times = [stamps[f.name] for f in files]
        back = next((i for i in range(1, len(times)) if not times[i] > times[i - 1]), None)
        if back is not None:  # known now, so refused before a replay starts rather than when it gets there
            raise CookbotError(f"{sidecar}: frame '{files[back].name}' at {times[back]:.10g} s is not later than "
                               f"'{files[back - 1].name}' before it at {times[back - 1]:.10g} s (frames are in the "
                               f"order of their file names)")
        return times
    if fps is None:
        raise CookbotError(f"{folder}: no frames.csv with timestamps and no frame rate; pass --fps or add fps to "
                           f"meta.yaml")
    return [i / fps for i in range(len(files))]


def _open_folder(folder: Path, fps: float | None) -> Recording:
    meta = _read_meta(folder)
    fps = fps if fps is not None else meta.fps
    files = sorted(p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
    for file in files:  # refused now rather than half way through a replay
        check_is_file(file, "a recording's frames are image files")
    timestamps = _folder_timestamps(folder, files, fps) if files else []

    def frames() -> Iterator[RecordedFrame]:
        for index, (file, stamp) in enumerate(zip(files, timestamps)):
            data = file.read_bytes()
            yield RecordedFrame(index, stamp, content_key(data), lambda data=data: decode_image(data), file)

    return Recording(folder, "folder", frames, meta.t_data, fps, len(files))


def _open_video(path: Path, fps: float | None) -> Recording:
    import cv2

    check_is_file(path, "a video is a file")
    capture = cv2.VideoCapture(str(path))
    if not capture.isOpened():
        raise CookbotError(f"{path}: OpenCV cannot open this video")
    native_fps = capture.get(cv2.CAP_PROP_FPS) or None
    length = int(capture.get(cv2.CAP_PROP_FRAME_COUNT)) or None
    width, height = int(capture.get(cv2.CAP_PROP_FRAME_WIDTH)), int(capture.get(cv2.CAP_PROP_FRAME_HEIGHT))
    capture.release()
    if width and height and not camera_shaped(width, height):  # 0: a size the container does not say
        raise CookbotError(f"{path}: its frames are {width} x {height} pixels, which no camera gives (at most "
                           f"{MAX_PIXELS:,} pixels, the long side at most {MAX_ASPECT} times the short)")
    rate = fps or native_fps
    if not rate:
        raise CookbotError(f"{path}: the video has no frame rate; pass --fps")
    if not MIN_FPS <= rate <= MAX_FPS:  # refused now, not once every frame has been encoded
        raise CookbotError(f"{path}: the video says {rate:g} frames per second, past {MIN_FPS:g} to {MAX_FPS:g}; "
                           f"pass its real rate with --fps")
    video_key = content_key(path.read_bytes())

    def frames() -> Iterator[RecordedFrame]:
        capture = cv2.VideoCapture(str(path))
        try:
            index = 0
            while True:
                ok, image = capture.read()
                if not ok:
                    break
                rgb = cv2.cvtColor(image, cv2.COLOR_BGR2RGB)
                yield RecordedFrame(index, index / rate, content_key(video_key.encode(), str(index).encode()),
                            lambda rgb=rgb: rgb)
                index += 1
        finally:
            capture.release()

    return Recording(path, "video", frames, _read_meta(path).t_data, rate, length)


_RAW_ENCODINGS = {"rgb8": (3, None), "bgr8": (3, "BGR"), "rgba8": (4, None), "bgra8": (4, "BGR"), "mono8": (1, None)}


def image_from_message(message) -> np.ndarray | None:
    """A `sensor_msgs/Image` or `CompressedImage` message to RGB, or None if it does not decode (or, read with a
    bag's own definition, lacks the fields of one)."""
    try:
        return _image_from_message(message)
    except (AttributeError, TypeError):
        return None


def _image_from_message(message) -> np.ndarray | None:
    if hasattr(message, "format"):  # CompressedImage
        return decode_image(bytes(message.data))
    layout = _RAW_ENCODINGS.get(message.encoding)
    if layout is None:
        return None
    channels, order = layout
    if not camera_shaped(message.width, message.height):
        return None
    data = np.frombuffer(bytes(message.data), np.uint8)
    if message.step < message.width * channels or data.size < message.height * message.step:
        return None  # rows shorter than the image is wide, or fewer rows than it is high: corrupt
    rows = data[: message.height * message.step].reshape(message.height, message.step)
    image = rows[:, : message.width * channels].reshape(message.height, message.width, channels)
    if channels == 1:
        return np.repeat(image, 3, axis=2)
    image = image[..., :3]
    return np.ascontiguousarray(image[..., ::-1] if order == "BGR" else image)


IMAGE_TYPES = ("sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage")
#: The ROS 2 distribution whose message definitions read a bag that stores none (bags before Iron).
DEFAULT_ROS_DISTRO = "humble"


def ros_distros() -> list[str]:
    """The ROS 2 distributions whose message definitions rosbags knows, oldest first."""
    from rosbags.typesys import Stores

    return [store.name.removeprefix("ROS2_").lower() for store in Stores if store.name.startswith("ROS2_")]


def _bag_typestore(path: Path, connection, distro: str):
    """The message types to read ``connection`` with: the bag's own definition where it stores one,
    the distribution's where it stores none (bags before Iron) or where its own does not parse (noted)."""
    from rosbags.interfaces import MessageDefinitionFormat
    from rosbags.typesys import Stores, get_types_from_idl, get_types_from_msg, get_typestore

    definition = connection.msgdef
    if definition.format != MessageDefinitionFormat.NONE:
        try:
            if definition.format == MessageDefinitionFormat.MSG:
                types = get_types_from_msg(definition.data, connection.msgtype)
            else:  # IDL: one document, or several each after a line of '=' and "IDL: name"
                separator = "=" * 80 + "\n"
                documents = ([part.split("\n", 1)[1] for part in definition.data.split(separator)[1:]]
                             if definition.data.startswith(separator) else [definition.data])
                types = {name: fields for idl in documents for name, fields in get_types_from_idl(idl).items()}
            typestore = get_typestore(Stores.EMPTY)
            typestore.register(types)
            return typestore
        except Exception as err:  # rosbags raises several error types for definitions it cannot parse
            reason = str(err).splitlines()[0] if str(err) else type(err).__name__
            print(f"cookbot: note: {path}: the bag's definition of {connection.msgtype} on {connection.topic} "
                  f"does not parse ({reason}); reading it with ROS 2 {distro}'s", file=sys.stderr)
    return get_typestore(getattr(Stores, f"ROS2_{distro.upper()}"))


def _topic_list(connections: list, most: int = 6) -> str:
    """``/a (type), /b (type), ...`` for an error message, shortened past ``most``; a bag's names as a terminal may
    show them (`printable`: a bag can hold any text)."""
    listed = [printable(f"{c.topic} ({c.msgtype})") for c in sorted(connections, key=lambda c: c.topic)]
    if len(listed) > most:
        listed = listed[:most] + [f"and {len(listed) - most} more"]
    return ", ".join(listed) or "none"


def _open_bag(path: Path, topic: str | None, distro: str) -> Recording:
    """A rosbag2 of any format version and storage (sqlite3, mcap); only the camera topic's type is read."""
    from rosbags.rosbag2 import Reader

    if distro not in ros_distros():
        raise CookbotError(f"{path}: unknown ROS 2 distribution '{distro}' (choose from {', '.join(ros_distros())})")
    bag = path if path.is_dir() else path.parent
    if not (bag / "metadata.yaml").is_file():
        raise CookbotError(f"{path}: not a readable rosbag2 (a {path.suffix} file is read from its bag folder, "
                           f"which must hold the bag's metadata.yaml)")
    try:
        stored = list(bag.iterdir())
    except OSError as err:
        raise CookbotError(f"{bag}: cannot read the bag folder ({err.strerror})") from None
    for storage in stored:  # bag_0.db3, bag_0.mcap.zstd, ...
        if any(suffix.lower() in BAG_SUFFIXES for suffix in storage.suffixes):
            check_is_file(storage, "a rosbag2's storage files are files")
    try:
        with Reader(bag) as reader:
            connections = list(reader.connections)
    except Exception as err:  # rosbags raises its own error types for each storage backend
        reason = str(err).splitlines()[0] if str(err) else type(err).__name__  # a YAML error spans lines
        raise CookbotError(f"{path}: not a readable rosbag2 ({reason})") from None
    images = sorted({c.topic for c in connections if c.msgtype in IMAGE_TYPES})
    if topic is None:
        if len(images) != 1:
            problem = "holds no sensor_msgs Image or CompressedImage topic" if not images else (
                "holds several image topics: choose the camera topic with --topic")
            raise CookbotError(f"{path}: {problem} (topics: {_topic_list(connections)})")
        topic = images[0]
    elif topic not in images:
        raise CookbotError(f"{path}: no sensor_msgs Image or CompressedImage topic '{printable(topic)}' "
                           f"(topics: {_topic_list(connections)})")
    chosen = [c for c in connections if c.topic == topic and c.msgtype in IMAGE_TYPES]
    typestores = {c.id: _bag_typestore(path, c, distro) for c in chosen}

    def frames() -> Iterator[RecordedFrame]:
        from rosbags.serde import SerdeError

        offset = 0.0  # header stamp less bag time, of the last message read: dates one that cannot be read
        with Reader(bag) as reader:
            camera = [c for c in reader.connections if c.topic == topic and c.msgtype in IMAGE_TYPES]
            for index, (connection, bag_time, raw) in enumerate(reader.messages(connections=camera)):
                try:
                    message = typestores[connection.id].deserialize_cdr(raw, connection.msgtype)
                    stamp = message.header.stamp.sec + message.header.stamp.nanosec * 1e-9
                except (SerdeError, AttributeError, TypeError):  # cut short, garbage, or a definition without header
                    yield RecordedFrame(index, bag_time * 1e-9 + offset, content_key(bytes(raw)), lambda: None)
                    continue
                if stamp == 0:
                    stamp = bag_time * 1e-9
                offset = stamp - bag_time * 1e-9
                yield RecordedFrame(index, stamp, content_key(bytes(raw)), lambda m=message: image_from_message(m))

    return Recording(path, "rosbag2", frames, _read_meta(path).t_data, None, sum(c.msgcount for c in chosen))


def open_recording(path: str | Path, fps: float | None = None, topic: str | None = None,
                   ros_distro: str = DEFAULT_ROS_DISTRO) -> Recording:
    """Open an image folder, a video file or a rosbag2 (folder, ``.mcap`` or ``.db3``; ``ros_distro``
    names the message definitions for a bag that stores none)."""
    path = Path(path)
    check_reachable(path, "recording")
    if fps is not None and not MIN_FPS <= fps <= MAX_FPS:
        raise CookbotError(f"{path}: the frame rate must be {MIN_FPS:g} to {MAX_FPS:g} frames per second, got {fps}")
    if path.is_dir() and (path / "metadata.yaml").is_file():
        return _open_bag(path, topic, ros_distro)
    if path.is_dir():
        return _open_folder(path, fps)
    if path.suffix.lower() in BAG_SUFFIXES:
        return _open_bag(path, topic, ros_distro)
    if path.suffix.lower() in VIDEO_SUFFIXES:
        return _open_video(path, fps)
    raise CookbotError(f"{path}: not a recording (an image folder, a video {'/'.join(VIDEO_SUFFIXES)}, "
                       f"or a rosbag2 folder, .mcap or .db3)")


def checked_frames(recording: Recording, on_corrupt: str = "skip") -> Iterator[RecordedFrame]:
    """The recording's frames, refusing any not later than the one before it, or none at all.

    Fewer frames than the container declares (a video cut short, whose reader just stops) are frames that do
    not decode, reported as ``on_corrupt`` says; but for a frame or 1 % short, or more frames than declared,
    since some containers (mkv, webm, an mp4's edit lists) only estimate their count.
    """
    previous = -np.inf
    count = 0
    for frame in recording.frames():
        if not frame.timestamp > previous:
            raise CookbotError(f"{recording.path}: frame {frame.index} is not later than the one before it "
                               f"({frame.timestamp} <= {previous} s)")
        previous = frame.timestamp
        count += 1
        yield frame
    if recording.length is not None and count < recording.length - max(1, recording.length // 100):
        _report(f"{recording.path}: only {count} of its {recording.length} frames could be read; the rest do "
                f"not decode", on_corrupt)
    if count == 0:
        raise CookbotError(f"{recording.path}: the recording holds no frames")


def report_corrupt(recording: Recording, frame: RecordedFrame, on_corrupt: str) -> None:
    """A frame did not decode: ``fail`` refuses the recording, ``skip`` says so on stderr and goes on. The frame's
    own file is named where it has one, as its index alone does not say which file to look at."""
    _report(f"{frame.file or recording.path}: frame {frame.index} (t = {frame.timestamp:.3f} s) does not decode",
            on_corrupt)


def _report(message: str, on_corrupt: str) -> None:
    """What `report_corrupt` does with its message, for frames that came out of the recording or did not come."""
    if on_corrupt == "fail":
        raise CookbotError(message + " (use --on-corrupt skip to leave such frames out)")
    print(f"cookbot: warning: {message}; skipped", file=sys.stderr)


class FolderWriter:
    """Writes a recording folder frame by frame (PNG + frames.csv), then its meta.yaml on `close`."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self._sidecar = open(self.folder / "frames.csv", "w", newline="")
        self._csv = csv.writer(self._sidecar)
        self._csv.writerow(["file", "timestamp"])
        self.count = 0

    def add(self, image: np.ndarray, timestamp: float) -> None:
        from PIL import Image

        name = f"frame_{self.count:06d}.png"
        Image.fromarray(np.asarray(image, np.uint8)).save(self.folder / name, compress_level=1)
        self._csv.writerow([name, repr(float(timestamp))])
        self._sidecar.flush()  # a recording killed while it is written keeps each saved frame's timestamp
        self.count += 1

    def close(self, fps: float | None = None, t_data: float | None = None, **meta: object) -> Path:
        self._sidecar.close()
        fields = {key: value for key, value in {"fps": fps, "t_data": t_data, **meta}.items() if value is not None}
        (self.folder / "meta.yaml").write_text(yaml.safe_dump(fields, sort_keys=False))
        return self.folder


def write_folder(frames: list[tuple[np.ndarray, float]], folder: str | Path, fps: float | None = None,
                 t_data: float | None = None, **meta: object) -> Path:
    """Write RGB frames with their timestamps as a recording folder (PNG + frames.csv + meta.yaml)."""
    writer = FolderWriter(folder)
    for image, stamp in frames:
        writer.add(image, stamp)
    return writer.close(fps, t_data, **meta)
