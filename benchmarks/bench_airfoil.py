"""Time the MH117 airfoil model (goal: values + all 8 derivatives for 300 points <= 0.2 ms).

Also times the first (cold) SMT fit into an empty cache folder, loading the cached fit (goal:
well under 1 s), and the complex-step evaluation. Random points in the operating range:
alpha -10..25 deg, Re 4e5..3e6, Mach 0.2..0.6.

    python benchmarks/bench_airfoil.py [--points 300] [--repeats 2000] [--no-cold]
"""

import argparse
import tempfile
import time
import timeit

import numpy as np


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--points", type=int, default=300)
    p.add_argument("--repeats", type=int, default=2000)
    p.add_argument("--no-cold", action="store_true",
                   help="skip the cold-fit timing and use the user's cache folder")
    args = p.parse_args()

    t0 = time.perf_counter()
    from propnoise.airfoils import load_airfoil
    print(f"import propnoise.airfoils: {time.perf_counter() - t0:.2f} s")

    with tempfile.TemporaryDirectory() as tmp:
        cache = None if args.no_cold else tmp
        if not args.no_cold:
            t0 = time.perf_counter()
            load_airfoil("mh117", cache_dir=cache)
            print(f"cold fit (empty cache, SMT RMTB + grid sampling): "
                  f"{time.perf_counter() - t0:.2f} s")
        t0 = time.perf_counter()
        foil = load_airfoil("mh117", cache_dir=cache)
        print(f"load {'cached' if foil.cache_info['from_cache'] else 'fresh'} fit: "
              f"{time.perf_counter() - t0:.3f} s")

    rng = np.random.default_rng(0)
    n = args.points
    alpha = rng.uniform(np.radians(-10), np.radians(25), n)
    re_number = 10 ** rng.uniform(np.log10(4e5), np.log10(3e6), n)
    mach = rng.uniform(0.2, 0.6, n)
    foil.evaluate(alpha, re_number, mach)
    times = np.array(timeit.repeat(lambda: foil.evaluate(alpha, re_number, mach),
                                   number=args.repeats // 10, repeat=10)) / (args.repeats // 10)
    print(f"evaluate, {n} points, values + 8 derivatives: best {times.min() * 1e3:.3f} ms, "
          f"median {np.median(times) * 1e3:.3f} ms (goal 0.2 ms)")
    ac = alpha.astype(complex) + 1e-30j
    times = np.array(timeit.repeat(lambda: foil.evaluate(ac, re_number, mach),
                                   number=args.repeats // 10, repeat=10)) / (args.repeats // 10)
    print(f"evaluate, complex step: best {times.min() * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
