"""The job store keeps what the API serves as strict JSON (a real SQLite file)."""
import json

import numpy as np

from engine.spec import load_case
from jobs.store import JobStore
from tests.conftest import CASES


def test_a_figure_that_could_not_be_measured_is_stored_as_null(tmp_path):
    store = JobStore(tmp_path)
    job = store.submit(load_case(CASES / "hydrostatic_2d.yaml"))
    store.claim("worker-1", job["id"])
    store.add_event(job["id"], {"kind": "detachment", "volume_m3": np.float64(1e-9),
                                "centroid_m": np.array([0.0, np.nan, -1e-3])})
    assert store.finish(job["id"], "succeeded", summary={"metrics": {"contact_angle_deg": float("nan"),
                                                                     "steps": np.int64(12)}})
    assert store.get(job["id"])["summary"] == {"metrics": {"contact_angle_deg": None, "steps": 12}}
    (event,) = store.events(job["id"])
    assert event["centroid_m"] == [0.0, None, -1e-3] and event["volume_m3"] == 1e-9
    assert store.get(job["id"])["drops"] == 1
    json.dumps(store.get(job["id"]), allow_nan=False)      # what the API serves must encode
