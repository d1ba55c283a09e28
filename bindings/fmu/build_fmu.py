"""Builds the FMI 2.0 co-simulation FMU of the sampled controller:
target/fmu/AsvFixedTimeController.fmu (modelDescription.xml and
binaries/<platform>/AsvFixedTimeController.so), in one command:

    python3 bindings/fmu/build_fmu.py
"""

import pathlib
import platform
import subprocess
import sys
import zipfile

REPO = pathlib.Path(__file__).resolve().parents[2]
MODEL = "AsvFixedTimeController"


def main() -> int:
    if sys.platform != "linux" or platform.machine() not in ("x86_64", "AMD64"):
        print("this script packs the linux64 binary only")
        return 1
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "asv-fixed-time-fmu"], cwd=REPO, check=True)
    xml = subprocess.run(["cargo", "run", "--release", "-q", "-p", "asv-fixed-time-fmu", "--bin", "model-description"],
                         cwd=REPO, check=True, capture_output=True, text=True).stdout
    out = REPO / "target" / "fmu"
    out.mkdir(parents=True, exist_ok=True)
    fmu = out / f"{MODEL}.fmu"
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("modelDescription.xml", xml)
        z.write(REPO / "target" / "release" / "libasv_fixed_time_fmu.so", f"binaries/linux64/{MODEL}.so")
    print(fmu)
    return 0


if __name__ == "__main__":
    sys.exit(main())
