"""Start-up costs: numba compile on a cold cache vs load on a warm cache, model load.

    python benchmarks/startup.py
Each figure is measured in a fresh subprocess (cold: NUMBA_CACHE_DIR set to an empty
folder, so nothing is cached).
"""
import json
import os
import subprocess
import sys
import tempfile

CHILD = r"""
import json, time
t0 = time.perf_counter()
import numpy as np
from streamface.model.face import load
from streamface.model.face import default_model_path
t1 = time.perf_counter()
m = load(default_model_path())
t2 = time.perf_counter()
from streamface.model.deform import Deformer
d = Deformer(m)                                  # build_basis: compile or cache load
t3 = time.perf_counter()
d.apply(np.zeros(22))                            # apply_basis: compile or cache load
t4 = time.perf_counter()
from streamface.model import _kernels as K
K.vertex_normals(m.vertices.astype(np.float32), m.triangles, np.empty((len(m.vertices), 3), np.float32))
t5 = time.perf_counter()
print(json.dumps({"import_s": t1 - t0, "model_load_s": t2 - t1, "kernels_s": (t3 - t2) + (t4 - t3) + (t5 - t4)}))
"""


def run(env):
    out = subprocess.run([sys.executable, "-c", CHILD], env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        cold = run(env)
        warm = [run(env) for _ in range(3)]
    warm_k = sorted(w["kernels_s"] for w in warm)[1]
    print(f"{'step':<34}{'seconds':>10}")
    print(f"{'import streamface + numpy':<34}{cold['import_s']:>10.3f}")
    print(f"{'model load + validation':<34}{sorted(w['model_load_s'] for w in warm)[1]:>10.3f}")
    print(f"{'numba kernels, cold cache (compile)':<34}{cold['kernels_s']:>10.3f}")
    print(f"{'numba kernels, warm cache (median)':<34}{warm_k:>10.3f}")


if __name__ == "__main__":
    main()
