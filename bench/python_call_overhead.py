"""What a Python call adds to the C++ time of the same analysis (docs/PERFORMANCE.md, "Python").

    PYTHONPATH=build/python /usr/bin/python3 bench/python_call_overhead.py [--repeat 15]
    build/bench/bench_command --benchmark_repetitions=5   # the C++ side, same commands

The module runs the command in-process (apps/app_common.h, CommandCapture); the C++ side is
bench_command.cpp doing exactly that without Python. Here: the process CPU time of the Python
call (argument checks, the in-process command, the document converted to Python objects, the
result object, the simulation's arrays), median of --repeat calls. Not a test: a measurement.
"""
import argparse
import statistics
import time

import flapbody


def median_cpu(call, repeat):
    call()  # warm: the first call pays the imports and page faults
    times = []
    for _ in range(repeat):
        t0 = time.process_time()
        call()
        times.append(time.process_time() - t0)
    return statistics.median(times)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--repeat", type=int, default=15)
    p.add_argument("--model", default="urdf/hawkmoth.urdf")
    a = p.parse_args()
    m = flapbody.Model(a.model)
    cases = {
        "stability --method series": lambda: m.stability(method="series"),
        "simulate --cycles 10 --samples-per-cycle 1000":
            lambda: m.simulate(cycles=10, samples_per_cycle=1000),
    }
    for name, call in cases.items():
        print(f"{name}: {1e3 * median_cpu(call, a.repeat):.1f} ms CPU (median of {a.repeat})")
    sim = m.simulate(cycles=10, samples_per_cycle=1000)
    print(f"simulate hands over {len(sim.t)} samples: x {sim.x.shape}, force {sim.force.shape}")


if __name__ == "__main__":
    main()
