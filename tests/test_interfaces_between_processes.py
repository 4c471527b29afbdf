"""vtap_interfaces travel between two real processes over Fast DDS: a topic and an action with feedback."""
import json
import os


def test_packing_metrics_and_run_taps_between_processes(run_peer):
    server = run_peer("throwaway_tap_server.py")
    assert server.stdout.readline().strip() == "ready", server.stderr.read()
    client = run_peer("metrics_and_taps_client.py", "7")
    out, err = client.communicate(timeout=90)
    assert client.returncode == 0, f"client failed: {out}\n{err}"
    report = json.loads(out.strip().splitlines()[-1])

    metrics = report["metrics"]
    assert metrics["frame_id"] == "container"
    assert metrics["particle_count"] == 1234
    assert metrics["bulk_packing_fraction"] == 0.6
    assert metrics["layer_packing_fraction"] == [0.55, 0.61]

    assert report["accepted"]
    # Feedback is best effort by design of ROS actions, but on localhost all of it should arrive, in order.
    assert report["feedback_taps"] == list(range(1, 8))
    assert report["result"] == {"success": True, "message": "ran 7 taps", "tap_index": list(range(1, 8)),
                                "total_taps": 7}


def test_the_run_is_isolated():
    # Guard the isolation the other tests rely on: an own domain, discovery limited to this machine.
    assert 1 <= int(os.environ["ROS_DOMAIN_ID"]) <= 100
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
