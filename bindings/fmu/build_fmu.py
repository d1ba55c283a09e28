"""Builds the two FMI 2.0 co-simulation FMUs, in one command:

    python3 bindings/fmu/build_fmu.py

target/fmu/AsvFixedTimeController.fmu (the sampled controller) and
target/fmu/AsvCyberShip2.fmu (the vessel), each its modelDescription.xml and
binaries/linux64/<modelIdentifier>.so. Both binaries are the one shared
object of the crate asv-fixed-time-fmu, which serves the model whose GUID
the master passes to fmi2Instantiate. It is built with `-p` alone, so the C
ABI crate's `export` feature stays off and the object exports fmi2* only.
"""

import pathlib
import platform
import subprocess
import sys
import zipfile

REPO = pathlib.Path(__file__).resolve().parents[2]
MODELS = {"controller": "AsvFixedTimeController", "vessel": "AsvCyberShip2"}


def main() -> int:
    if sys.platform != "linux" or platform.machine() not in ("x86_64", "AMD64"):
        print("this script packs the linux64 binary only")
        return 1
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "asv-fixed-time-fmu"], cwd=REPO, check=True)
    out = REPO / "target" / "fmu"
    out.mkdir(parents=True, exist_ok=True)
    for kind, model in MODELS.items():
        xml = subprocess.run(["cargo", "run", "--release", "-q", "-p", "asv-fixed-time-fmu", "--bin",
                              "model-description", "--", kind],
                             cwd=REPO, check=True, capture_output=True, text=True).stdout
        fmu = out / f"{model}.fmu"
        with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("modelDescription.xml", xml)
            z.write(REPO / "target" / "release" / "libasv_fixed_time_fmu.so", f"binaries/linux64/{model}.so")
        print(fmu)
    return 0


if __name__ == "__main__":
    sys.exit(main())
