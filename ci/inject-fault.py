#!/usr/bin/env python3
"""Make a copy of a galio dataset with one fault of a real drive injected (issue 16's table).

For measuring how galio copes with the faults (ci/bench-faults.sh, ci/bench-imu-gaps.sh), e.g.

  ci/inject-fault.py /work/data/industrial-21 /tmp/ind-jump gps-jump --t0 80 --duration 40 --jump 100
  ci/inject-fault.py /work/data/harbor-21 /tmp/harb-ramp gps-ramp --t0 80 --duration 120 \
      --ramp 0.5 --max 30
  ci/inject-fault.py /work/data/harbor-21 /tmp/harb-imu imu-gap --t0 100 --duration 2

Faults (times on the dataset clock: seconds since meta.yaml's start_time_utc; docs/formats.md):
  gps-jump      --t0 --duration --jump M [--bearing DEG]: every fix in [t0, t0 + duration) is
                moved M metres (a reflected signal locked onto, a spoofer)
  gps-ramp      --t0 --duration --ramp R [--max M] [--bearing DEG]: the shift grows R m/s from
                t0 (capped at M metres) until t0 + duration, then drops back to zero (multipath)
  gps-outage    --t0 --duration: no sentence of the epochs in [t0, t0 + duration) (a tunnel)
  nmea-garbage  [--every N] [--seed S]: 1 to 40 random bytes (any but '$') after every Nth line
                of gnss.nmea (default 10), between the sentences (a noisy serial line)
  imu-gap       --t0 --duration: no imu.csv row with t0 < t < t0 + duration (a serial hiccup)
  lidar-gap     --t0 --duration: no lidar/index.csv row with t0 <= t_start < t0 + duration
  pcd-broken    --t0 [--spacing S]: five revolutions broken, the first starting at or after
                t0 + k * spacing (default 5 s) for k = 0..4: missing, truncated to half,
                zero-byte, garbage, and one point's ring set to 16 (a VLP-16 has rings 0..15)
  index-swap    --t0: the lidar/index.csv row of the first revolution starting at or after t0
                swapped with the next one
  index-dup     --t0: that row written twice (a logger repeating a line)

GPS faults move only the positions (GGA, RMC and GLL latitude and longitude, re-encoded with
the same number of decimals and a correct checksum); speeds, courses, DOPs and satellites stay:
a multipath bias moves the pseudoranges, not the Doppler. Every file of the dataset is
hard-linked (cp -al), so the copy costs next to no disk; a changed file is written anew (never
through the link: the source is never modified). DST must not exist. Bad input: a message
naming the file and line, exit 2.
"""

import argparse
import datetime
import math
import os
import random
import re
import struct
import subprocess
import sys

A_WGS84 = 6378137.0  # [m] semi-major axis
E2_WGS84 = 6.69437999014e-3  # first eccentricity squared


def fail(msg):
    print(f"inject-fault: {msg}", file=sys.stderr)
    sys.exit(2)


def checksum(body):
    c = 0
    for ch in body:
        c ^= ord(ch)
    return f"{c:02X}"


def start_time_unix(meta_path):
    try:
        text = open(meta_path).read()
    except OSError as e:
        fail(f"{meta_path}: {e.strerror}")
    m = re.search(r"^start_time_utc:\s*(\S+)", text, re.M)
    if not m:
        fail(f"{meta_path}: no start_time_utc")
    try:
        t = datetime.datetime.strptime(m.group(1), "%Y-%m-%dT%H:%M:%SZ")
    except ValueError:
        fail(f"{meta_path}: start_time_utc '{m.group(1)}' is not YYYY-MM-DDTHH:MM:SSZ")
    return t.replace(tzinfo=datetime.timezone.utc).timestamp()


def seconds_of_day(hhmmss):
    return int(hhmmss[0:2]) * 3600 + int(hhmmss[2:4]) * 60 + float(hhmmss[4:])


def parse_angle(value, hemi, deg_digits):
    deg = int(value[:deg_digits])
    minutes = float(value[deg_digits:])
    a = deg + minutes / 60.0
    return -a if hemi in ("S", "W") else a


def format_angle(a, deg_digits, decimals, positive, negative):
    hemi = positive if a >= 0 else negative
    a = abs(a)
    deg = int(a)
    minutes = round((a - deg) * 60.0, decimals)
    if minutes >= 60.0:
        deg, minutes = deg + 1, minutes - 60.0
    width = 3 + decimals if decimals > 0 else 2
    return f"{deg:0{deg_digits}d}{minutes:0{width}.{decimals}f}", hemi


def shift_latlon(lat, lon, east_m, north_m):
    phi = math.radians(lat)
    s = math.sqrt(1.0 - E2_WGS84 * math.sin(phi) ** 2)
    r_north = A_WGS84 * (1.0 - E2_WGS84) / s**3  # meridian radius of curvature
    r_east = A_WGS84 / s * math.cos(phi)  # radius of the parallel
    return lat + math.degrees(north_m / r_north), lon + math.degrees(east_m / r_east)


# The sentence types carrying a position: (index of latitude field, index of the time field).
POSITION_FIELDS = {"GGA": (2, 1), "RMC": (3, 1), "GLL": (1, 5)}


def shift_sentence(line, where, shift_at, start_s):
    """The sentence with its position moved by shift_at(t) metres (east, north), or as it was."""
    if not line.startswith("$") or "*" not in line:
        return line
    body = line[1 : line.rindex("*")]
    fields = body.split(",")
    kind = fields[0][2:]
    if kind not in POSITION_FIELDS:
        return line
    i_lat, i_time = POSITION_FIELDS[kind]
    if len(fields) <= i_lat + 3 or not fields[i_lat] or not fields[i_lat + 2]:
        return line  # no position (no fix): nothing to move
    try:
        t = seconds_of_day(fields[i_time]) - start_s
        if t < -43200:
            t += 86400  # past midnight
        shift = shift_at(t)
        if shift is None:
            return line
        lat = parse_angle(fields[i_lat], fields[i_lat + 1], 2)
        lon = parse_angle(fields[i_lat + 2], fields[i_lat + 3], 3)
    except (ValueError, IndexError):
        fail(f"{where}: {kind} sentence with an unreadable time or position field")
    lat, lon = shift_latlon(lat, lon, *shift)
    lat_dec = len(fields[i_lat].split(".")[1]) if "." in fields[i_lat] else 0
    lon_dec = len(fields[i_lat + 2].split(".")[1]) if "." in fields[i_lat + 2] else 0
    fields[i_lat], fields[i_lat + 1] = format_angle(lat, 2, lat_dec, "N", "S")
    fields[i_lat + 2], fields[i_lat + 3] = format_angle(lon, 3, lon_dec, "E", "W")
    body = ",".join(fields)
    return f"${body}*{checksum(body)}"


def sentence_time(line, start_s):
    """The dataset time of a timed position sentence (GGA, RMC, GLL), else None."""
    if not line.startswith("$") or "*" not in line:
        return None
    fields = line[1 : line.rindex("*")].split(",")
    kind = fields[0][2:]
    if kind not in POSITION_FIELDS:
        return None
    i_time = POSITION_FIELDS[kind][1]
    if len(fields) <= i_time or len(fields[i_time]) < 6:
        return None
    try:
        t = seconds_of_day(fields[i_time]) - start_s
    except ValueError:
        return None
    return t + 86400 if t < -43200 else t  # past midnight


def read_lines(path):
    """The lines of a text file as (text, line end) pairs."""
    try:
        with open(path, newline="") as f:
            raw = f.readlines()
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    out = []
    for line in raw:
        end = "\r\n" if line.endswith("\r\n") else ("\n" if line.endswith("\n") else "")
        out.append((line[: len(line) - len(end)], end))
    return out


def replace_file(path, data):
    """Writes `data` (str or bytes) as a new file at `path`, replacing the hard link there."""
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)
    os.replace(tmp, path)


def join_lines(lines):
    return "".join(text + end for text, end in lines)


class Dataset:
    """The faulted copy: the source hard-linked, each changed file written anew."""

    def __init__(self, src, dst):
        self.src, self.dst = src, dst

    def src_path(self, *parts):
        return os.path.join(self.src, *parts)

    def dst_path(self, *parts):
        return os.path.join(self.dst, *parts)

    def start_s(self):
        return start_time_unix(self.src_path("meta.yaml")) % 86400

    def index_rows(self):
        """lidar/index.csv as (header, [(file, t_start, line), ...])."""
        path = self.src_path("lidar", "index.csv")
        lines = read_lines(path)
        if not lines:
            fail(f"{path}: empty")
        rows = []
        for n, (text, end) in enumerate(lines[1:], 2):
            fields = text.split(",")
            try:
                rows.append((fields[0], float(fields[1]), (text, end)))
            except (IndexError, ValueError):
                fail(f"{path}:{n}: field 't_start' is not a number")
        return lines[0], rows

    def first_row_at(self, rows, t):
        """The index of the first revolution starting at or after t."""
        for i, row in enumerate(rows):
            if row[1] >= t:
                return i
        fail(f"{self.src_path('lidar', 'index.csv')}: no revolution starts at or after {t} s")


def gnss_shift(ds, a):
    """gps-jump and gps-ramp: the positions moved by shift_at(t)."""
    ue, un = math.sin(math.radians(a.bearing)), math.cos(math.radians(a.bearing))

    def shift_at(t):
        if not (a.t0 <= t < a.t0 + a.duration):
            return None
        m = a.jump if a.kind == "gps-jump" else min(a.ramp * (t - a.t0), a.max)
        return (m * ue, m * un)

    nmea, start_s = ds.src_path("gnss.nmea"), ds.start_s()
    out, moved = [], 0
    for n, (text, end) in enumerate(read_lines(nmea), 1):
        new = shift_sentence(text, f"{nmea}:{n}", shift_at, start_s)
        moved += new != text
        out.append((new, end))
    return {"gnss.nmea": join_lines(out)}, f"{moved} sentences moved"


def gps_outage(ds, a):
    """The lines of every epoch whose time is in the window: its timed sentence and those after."""
    start_s, epoch_t = ds.start_s(), None
    out, dropped = [], 0
    for text, end in read_lines(ds.src_path("gnss.nmea")):
        t = sentence_time(text, start_s)
        epoch_t = t if t is not None else epoch_t
        if epoch_t is not None and a.t0 <= epoch_t < a.t0 + a.duration:
            dropped += 1
            continue
        out.append((text, end))
    return {"gnss.nmea": join_lines(out)}, f"{dropped} lines dropped"


def nmea_garbage(ds, a):
    rng = random.Random(a.seed)
    alphabet = bytes(b for b in range(256) if b != ord("$"))
    out, chunks = bytearray(), 0
    for n, (text, end) in enumerate(read_lines(ds.src_path("gnss.nmea")), 1):
        out += (text + end).encode()
        if n % a.every == 0:
            out += bytes(rng.choice(alphabet) for _ in range(rng.randint(1, 40)))
            chunks += 1
    return {"gnss.nmea": bytes(out)}, f"{chunks} chunks of garbage inserted"


def imu_gap(ds, a):
    path = ds.src_path("imu.csv")
    lines = read_lines(path)
    out = [lines[0]] if lines else []
    for n, (text, end) in enumerate(lines[1:], 2):
        try:
            t = float(text.split(",")[0])
        except ValueError:
            fail(f"{path}:{n}: field 't' is not a number")
        if not (a.t0 < t < a.t0 + a.duration):
            out.append((text, end))
    return {"imu.csv": join_lines(out)}, f"{len(lines) - len(out)} IMU rows cut"


def lidar_gap(ds, a):
    header, rows = ds.index_rows()
    kept = [r[2] for r in rows if not (a.t0 <= r[1] < a.t0 + a.duration)]
    text = join_lines([header] + kept)
    return {os.path.join("lidar", "index.csv"): text}, f"{len(rows) - len(kept)} revolutions cut"


def index_change(ds, a):
    header, rows = ds.index_rows()
    i = ds.first_row_at(rows, a.t0)
    if i + 1 >= len(rows):
        fail(f"{ds.src_path('lidar', 'index.csv')}: no revolution after the one at {rows[i][1]} s")
    lines = [r[2] for r in rows]
    if a.kind == "index-swap":
        lines[i], lines[i + 1] = lines[i + 1], lines[i]
        what = f"rows {i + 2} and {i + 3} swapped"
    else:
        lines.insert(i + 1, lines[i])
        what = f"row {i + 2} written twice"
    return {os.path.join("lidar", "index.csv"): join_lines([header] + lines)}, what


def pcd_ring_bytes(path, point, ring):
    """A PCD's bytes with the ring of one point set (binary layout, a uint16 'ring' field)."""
    data = open(path, "rb").read()
    at = data.find(b"DATA binary\n")
    if at < 0:
        fail(f"{path}: not a binary PCD")
    head = dict(
        (line.split(" ", 1) + [""])[:2] for line in data[:at].decode().splitlines() if line
    )
    names, sizes = head["FIELDS"].split(), [int(s) for s in head["SIZE"].split()]
    counts = [int(c) for c in head.get("COUNT", " ".join("1" * len(names))).split()]
    if "ring" not in names or sizes[names.index("ring")] != 2:
        fail(f"{path}: no 2-byte field 'ring'")
    k = names.index("ring")
    record = sum(s * c for s, c in zip(sizes, counts))
    offset = at + 12 + point * record + sum(s * c for s, c in zip(sizes[:k], counts[:k]))
    if offset + 2 > len(data):
        fail(f"{path}: fewer than {point + 1} points")
    return data[:offset] + struct.pack("<H", ring) + data[offset + 2 :]


def pcd_broken(ds, a):
    _, rows = ds.index_rows()
    files, done = {}, []
    for k, kind in enumerate(("missing", "truncated", "zero-byte", "garbage", "ring 16")):
        name = rows[ds.first_row_at(rows, a.t0 + k * a.spacing)][0]
        rel, src = os.path.join("lidar", name), ds.src_path("lidar", name)
        if kind == "missing":
            files[rel] = None
        elif kind == "truncated":
            files[rel] = open(src, "rb").read()[: os.path.getsize(src) // 2]
        elif kind == "zero-byte":
            files[rel] = b""
        elif kind == "garbage":
            files[rel] = random.Random(a.seed).randbytes(os.path.getsize(src) // 10)
        else:
            files[rel] = pcd_ring_bytes(src, 100, 16)
        done.append(f"{name} {kind}")
    return files, ", ".join(done)


FAULTS = {
    "gps-jump": (gnss_shift, ("t0", "duration", "jump")),
    "gps-ramp": (gnss_shift, ("t0", "duration", "ramp")),
    "gps-outage": (gps_outage, ("t0", "duration")),
    "nmea-garbage": (nmea_garbage, ()),
    "imu-gap": (imu_gap, ("t0", "duration")),
    "lidar-gap": (lidar_gap, ("t0", "duration")),
    "pcd-broken": (pcd_broken, ("t0",)),
    "index-swap": (index_change, ("t0",)),
    "index-dup": (index_change, ("t0",)),
}


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("src", help="dataset folder (meta.yaml, imu.csv, lidar/, gnss.nmea, ...)")
    p.add_argument("dst", help="the faulted copy (must not exist)")
    p.add_argument("kind", choices=sorted(FAULTS), help="the fault (above)")
    p.add_argument("--t0", type=float, help="start of the fault [s, dataset clock]")
    p.add_argument("--duration", type=float, help="how long it lasts [s]")
    p.add_argument("--jump", type=float, help="gps-jump: the shift [m]")
    p.add_argument("--ramp", type=float, help="gps-ramp: the shift's growth [m/s]")
    p.add_argument("--max", type=float, default=math.inf, help="gps-ramp: its cap [m]")
    p.add_argument("--bearing", type=float, default=90.0, help="direction [deg from north]")
    p.add_argument("--every", type=int, default=10, help="nmea-garbage: lines between chunks")
    p.add_argument("--spacing", type=float, default=5.0, help="pcd-broken: [s] between faults")
    p.add_argument("--seed", type=int, default=1, help="of the random garbage")
    a = p.parse_args()
    for name in ("t0", "duration", "jump", "ramp", "max", "bearing", "spacing"):
        v = getattr(a, name)
        if v is not None and math.isnan(v):
            fail(f"--{name} is not a number")
    for name in FAULTS[a.kind][1]:
        if getattr(a, name) is None:
            fail(f"{a.kind} needs --{name}")
    if a.duration is not None and a.duration <= 0:
        fail(f"--duration must be positive, not {a.duration}")
    if a.every < 1 or a.spacing <= 0:
        fail("--every and --spacing must be positive")
    return a


def main():
    a = parse_args()
    for f in ("meta.yaml", "imu.csv", os.path.join("lidar", "index.csv")):
        if not os.path.isfile(os.path.join(a.src, f)):
            fail(f"{os.path.join(a.src, f)}: no such file")
    if os.path.exists(a.dst):
        fail(f"{a.dst}: exists already")
    ds = Dataset(a.src, a.dst)
    files, what = FAULTS[a.kind][0](ds, a)  # everything read and checked before DST appears
    tmp = a.dst + ".partial"
    subprocess.run(["rm", "-rf", tmp], check=True)
    subprocess.run(["cp", "-al", a.src, tmp], check=True)
    for rel, data in files.items():
        path = os.path.join(tmp, rel)
        if data is None:
            os.remove(path)  # the link only
        else:
            replace_file(path, data)
    os.rename(tmp, a.dst)
    print(f"inject-fault: {a.dst}: {a.kind}: {what}")


if __name__ == "__main__":
    main()
