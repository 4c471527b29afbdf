"""`vtap sila [--address A] [--port N] [--cert PEM --key PEM | --insecure] [--discovery] [--no-start] [--bridge]`.

The virtual tester as a SiLA 2 server (vtap_sila, feature TappedDensityTester): an orchestrator connects with any
SiLA 2 client and calls RunTapTest / CancelTapTest, reads TesterState and LastReport. The server drives the node set
through its public ROS interfaces (vtap_bringup.experiment_client), and starts that node set itself (sim + tapper,
supervised) unless one is running already.

Encryption: SiLA 2 asks for TLS. Give --cert and --key (PEM files). Without them the server speaks plain text, which
is allowed on a loopback address only (the default 127.0.0.1: nothing leaves the machine); any other address needs
the certificate or an explicit --insecure. Server discovery (mDNS/zeroconf) is off unless --discovery.
"""
from __future__ import annotations

import argparse
import ipaddress
import pathlib
import sys
import time

from vtap_bringup.commands import Command

DEFAULT_PORT = 50052


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--address", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    parser.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"TCP port (default {DEFAULT_PORT})")
    parser.add_argument("--cert", default=None, help="PEM certificate chain for TLS (with --key)")
    parser.add_argument("--key", default=None, help="PEM private key for TLS (with --cert)")
    parser.add_argument("--insecure", action="store_true",
                        help="plain text on a non-loopback address (SiLA 2 asks for TLS: test networks only)")
    parser.add_argument("--discovery", action="store_true", help="announce the server by SiLA Server Discovery (mDNS)")
    parser.add_argument("--no-start", action="store_true", help="use a running node set, never start one")
    parser.add_argument("--bridge", action="store_true",
                        help="when starting the node set, also start the Foxglove WebSocket bridge")


def _is_loopback(address: str) -> bool:
    if address == "localhost":
        return True
    try:
        return ipaddress.ip_address(address).is_loopback
    except ValueError:
        return False


def _check(args: argparse.Namespace) -> str:
    """'' when the options are consistent, else what is wrong."""
    if not 1 <= args.port <= 65535:
        return f"--port {args.port} is out of range [1, 65535]"
    if (args.cert is None) != (args.key is None):
        return "--cert and --key go together (PEM certificate chain and private key)"
    for option, path in (("--cert", args.cert), ("--key", args.key)):
        if path is not None and not pathlib.Path(path).is_file():
            return f"{option} {path}: no such file"
    if args.cert is None and not args.insecure and not _is_loopback(args.address):
        return (f"--address {args.address} is not a loopback address: give --cert/--key for TLS, or --insecure to "
                "speak plain text on that network")
    return ""


def _bind_problem(address: str, port: int) -> str:
    """'' when address:port can be listened on now, else why not (checked before any node is started)."""
    import socket

    try:
        infos = socket.getaddrinfo(address, port, type=socket.SOCK_STREAM)
    except OSError as exc:
        return f"--address {address}: {exc}"
    family, kind, proto, _, sockaddr = infos[0]
    with socket.socket(family, kind, proto) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as servers do: a port in TIME_WAIT is free
        try:
            probe.bind(sockaddr)
        except OSError as exc:
            return f"cannot listen on {address}:{port} (--address, --port): {exc.strerror or exc}"
    return ""


def run(args: argparse.Namespace) -> int:
    from vtap_bringup.experiment_client import ClientError, ExperimentClient
    from vtap_bringup.supervisor import NodeExited, NodeSet, stop_on_signals
    from vtap_sila.tester_server import TesterServer

    problem = _check(args)
    if problem:
        print(f"vtap sila: {problem}", file=sys.stderr)
        return 2
    problem = _bind_problem(args.address, args.port)
    if problem:
        print(f"vtap sila: {problem}", file=sys.stderr)
        return 1
    nodes = None
    probe = ExperimentClient()
    try:
        present = probe.nodes_present(timeout_s=2.0)
    finally:
        probe.close()
    if not present:
        if args.no_start:
            print("vtap sila: no node set is running (start one with `vtap up`)", file=sys.stderr)
            return 1
        nodes = NodeSet(["sim", "tapper"] + (["bridge"] if args.bridge else [])).start()
        print(f"vtap sila: started the node set ({', '.join(f'{n.name} pid {n.proc.pid}' for n in nodes.nodes)})",
              flush=True)

    def connected_client() -> ExperimentClient:
        client = ExperimentClient(check=nodes.check if nodes is not None else None)
        client.wait_for_nodes(timeout_s=60.0)
        return client

    server = TesterServer(client_factory=connected_client)
    stop = stop_on_signals()
    try:
        if args.cert is not None:
            server.start(args.address, args.port, private_key=pathlib.Path(args.key).read_bytes(),
                         cert_chain=pathlib.Path(args.cert).read_bytes(), enable_discovery=args.discovery)
            mode = "TLS"
        else:
            server.start_insecure(args.address, args.port, enable_discovery=args.discovery)
            mode = "plain text (insecure)"
        print(f"vtap sila: SiLA 2 server on {args.address}:{args.port}, {mode}, feature TappedDensityTester; "
              "Ctrl-C stops it", flush=True)
        while not stop.is_set():
            if nodes is not None:
                nodes.check()
            time.sleep(0.2)
    except (NodeExited, ClientError, RuntimeError) as exc:
        print(f"vtap sila: {exc}", file=sys.stderr, flush=True)
        return 1
    finally:
        # each stage is logged with its time, so a slow shutdown shows where it waited
        started = time.monotonic()
        if server.running:
            print("vtap sila: stopping the SiLA server", flush=True)
            server.stop(grace_period=2.0)
        if nodes is not None:
            print(f"vtap sila: stopping the node set ({time.monotonic() - started:.1f} s)", flush=True)
            nodes.stop()
        print(f"vtap sila: shut down in {time.monotonic() - started:.1f} s", flush=True)
    print("vtap sila: stopped", flush=True)
    return 0


COMMAND = Command("sila", "Serve the tester as a SiLA 2 instrument (feature TappedDensityTester).", add_arguments,
                  run)
