#!/usr/bin/python3
"""Writes the benchmark manifest (JSON, stdout) of scripts/make_benchmark.sh.

Usage: benchmark_manifest.py OUT_DIR SEQUENCES_TSV
SEQUENCES_TSV rows: sequence name, motion type, mocap file, azimuth (deg).
Each entry describes one rendered sequence from its groundtruth.h5 and
synth.yaml; paths are relative to OUT_DIR.
"""
import datetime
import json
import sys
from pathlib import Path

import h5py
import yaml


def describe(out, name, motion_type, source, azimuth):
    seq = out / name
    config = yaml.safe_load((seq / "synth.yaml").read_text())
    with h5py.File(seq / "groundtruth.h5", "r") as gt:
        frames = int(gt["pose"].shape[0])
        fps = float(gt.attrs["fps"])
        status = gt.attrs["status"]
        width = int(gt["camera"].attrs["image_width"])
        height = int(gt["camera"].attrs["image_height"])
    return {
        "name": name,
        "motion_type": motion_type,
        "mocap": source,
        "azimuth_deg": float(azimuth),
        "frames": frames,
        "fps": fps,
        "width": width,
        "height": height,
        "video": f"{name}/video.avi",
        "groundtruth": f"{name}/groundtruth.h5",
        "camera": f"{name}/camera.yaml",
        "groundtruth_status": status.decode() if isinstance(status, bytes) else status,
        "retarget_residual_mm": config.get("retarget_residual_mm"),
        "largest_root_turn": config.get("largest_root_turn"),
        "start_time_s": config.get("start_time_s"),
        "clothing": config.get("clothing_source"),
    }


def main():
    out, table = Path(sys.argv[1]), Path(sys.argv[2])
    rows = [line.split("\t") for line in table.read_text().splitlines() if line]
    manifest = {
        "format": "conetrack.benchmark",
        "format_version": 1,
        "created": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "sequences": [describe(out, *row) for row in rows],
    }
    json.dump(manifest, sys.stdout, indent=2)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
