#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz targets (tests/fuzz/corpus/<target>/): small seeds cut
from data/ and the hostile inputs flemc must refuse or bound (ULog element, time-grid and
layout bombs, YAML document and nesting bombs, degenerate vehicles, oversized plans).
Run from anywhere: python3 tests/fuzz/make_corpus.py. The output is committed; rerunning it
rewrites the same files."""
import pathlib
import struct

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
CORPUS = HERE / "corpus"


def write(target, name, data):
    folder = CORPUS / target
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data if isinstance(data, bytes) else data.encode())


# ---------------------------------------------------------------- ULog
def ulog_header(start_us=1000):
    return bytes([0x55, 0x4C, 0x6F, 0x67, 0x01, 0x12, 0x35, 0x01]) + struct.pack("<Q", start_us)


def msg(kind, payload):
    return struct.pack("<HB", len(payload), ord(kind)) + payload


def fmt(text):
    return msg("F", text.encode())


def subscribe(name, msg_id, multi_id=0):
    return msg("A", struct.pack("<BH", multi_id, msg_id) + name.encode())


def data(msg_id, payload):
    return msg("D", struct.pack("<H", msg_id) + payload)


def attitude(t_us):
    return struct.pack("<Q4f", t_us, 1.0, 0.0, 0.0, 0.0)


# Nested zero-size formats: every level multiplies the elements a naive flattening walks by 65535.
fanout = ulog_header() + fmt("inner:char[0] c") + fmt("mid:inner[65535] m")
fanout += fmt("vehicle_attitude:uint64_t timestamp;mid[65535] x;float[4] q")
fanout += subscribe("vehicle_attitude", 1) + data(1, attitude(2000))
write("ulog", "bomb_element_fanout.ulg", fanout)
deeper = ulog_header() + fmt("l0:char[0] c") + fmt("l1:l0[65535] a") + fmt("l2:l1[65535] b")
deeper += fmt("top:uint64_t timestamp;l2[65535] x") + subscribe("top", 1) + subscribe("top", 2, 1)
write("ulog", "bomb_element_fanout_deeper.ulg", deeper)

# Attitude at 1, 2, 3 ms and once more 99 999 s later: a 1 kHz grid would hold 1e8 samples.
grid = ulog_header(0) + fmt("vehicle_attitude:uint64_t timestamp;float[4] q")
grid += subscribe("vehicle_attitude", 0)
for t_us in (1000, 2000, 3000, 99_999_000_000):
    grid += data(0, attitude(t_us))
write("ulog", "bomb_time_grid.ulg", grid)

# One format of 65 527 elements subscribed 1000 times (256 instances, then msg_ids reused).
layout = ulog_header() + fmt("vehicle_local_position:uint64_t timestamp;uint8_t[65527] v")
for i in range(1000):
    layout += subscribe("vehicle_local_position", i, i % 256)
write("ulog", "bomb_layout.ulg", layout)

# Seeds: the head of the sample PX4 log (its definitions and first data) and a tiny clean log.
px4 = (ROOT / "data/logs/cubeorange-mc-hop.ulg").read_bytes()
write("ulog", "seed_px4_head.ulg", px4[:6000])
tiny = ulog_header() + fmt("vehicle_attitude:uint64_t timestamp;float[4] q") + subscribe("vehicle_attitude", 0)
tiny += b"".join(data(0, attitude(1000 + 4000 * k)) for k in range(8))
write("ulog", "seed_tiny_attitude.ulg", tiny)

# ---------------------------------------------------------------- configs
write("config", "bomb_comma.yaml", ",")
write("config", "bomb_flow_comma.yaml", "{vehicle: iris},")
write("config", "bomb_nesting.yaml", "vehicle: " + "[" * 600 + "]" * 600 + "\n")
write("config", "tag_float.yaml", "vehicle: {preset: iris, mass: !!float 1.6}\n")
write("config", "nul_byte.yaml", b"vehicle: iris\nplan: {sample_rate_hz: 1\x000}\n")
for name, body in {
    "vehicle_rotor_speed_max_1e300": "{preset: iris, rotor_speed_max: 1e300}",
    "vehicle_mass_denormal": "{preset: iris, mass: 5e-324}",
    "vehicle_arm_length_1e308": "{preset: hummingbird, arm_length: 1e308}",
    "vehicle_inertia_1e-300": "{preset: iris, inertia: [1e-300, 1e-300, 1e-300]}",
    "vehicle_inertia_1e308": "{preset: iris, inertia: [1e308, 1e308, 1e308]}",
}.items():
    write("config", name + ".yaml", "vehicle: " + body + "\n")
waypoints = "  waypoints: [[0, 0, 1], [1, 0, 1], [1, 1, 1]]\n"
write("config", "plan_sample_rate_1e300.yaml", "vehicle: iris\nplan:\n" + waypoints + "  sample_rate_hz: 1e300\n")
write("config", "plan_sample_rate_1e7.yaml", "vehicle: iris\nplan:\n" + waypoints + "  sample_rate_hz: 1e7\n")
write("config", "seed_demo.yaml", (ROOT / "data/configs/demo.yaml").read_text())
write("config", "seed_identify_iris.yaml", (ROOT / "data/configs/identify-iris.yaml").read_text())
write("config", "seed_identify_crazyflie.yaml", (ROOT / "data/configs/identify-crazyflie.yaml").read_text())

# ---------------------------------------------------------------- CSV and the column map
def head(path, lines):
    return "".join((ROOT / path).read_text().splitlines(keepends=True)[:lines])


write("csv", "seed_crazyflie_head.csv", head("data/logs/crazyflie-motor_E8_log00.csv", 30))
write("csv", "seed_iris_head.csv", head("data/logs/gazebo-iris-quadrotor_model.csv", 30))
write("csv", "seed_quotes.csv", 't,"a ""q""",b\n# comment\n0,1,2\n\n1,"3",nan\n2,,true\n')
write("csv", "finding_name_with_trailing_blank.csv", 't,"a ",b\n# comment\n0,1,2\n\n1,"3",nan\n2,,true\n')  # a name the formatter wrote unquoted
write("csv", "wide_header.csv", ",".join(f"c{i}" for i in range(5000)) + "\n" + ",".join("1" * 5000) + "\n")
# The column-map target's first byte picks the map (0: crazyflie, 1: iris); the rest is the CSV.
write("column_map", "seed_crazyflie.bin", b"\x00" + head("data/logs/crazyflie-motor_E8_log00.csv", 60).encode())
write("column_map", "seed_iris.bin", b"\x01" + head("data/logs/gazebo-iris-quadrotor_model.csv", 60).encode())
