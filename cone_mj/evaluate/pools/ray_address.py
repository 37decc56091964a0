"""Probing a Ray address before ray.init: nothing listening there, or something that is not a Ray cluster,
ends in one line within a timeout, where ray.init alone would retry for many minutes."""

from __future__ import annotations

import os
import socket

from cone_mj.core.checks import last_line

CONNECT_TIMEOUT = 10.0  # seconds a Ray address gets to answer before the run ends (eval=ray eval.address=...)
# a gRPC server (Ray's GCS and its client server) answers HTTP/2's connection preface with a SETTINGS frame
_H2_PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + bytes([0, 0, 0, 4, 0, 0, 0, 0, 0])


def _host_port(address: str) -> tuple[str, int] | None:
    """(host, port) of HOST:PORT, [IPv6]:PORT or ray://HOST:PORT; None for anything else."""
    rest = address.removeprefix("ray://")
    host, sep, port = rest.rpartition(":")
    if not sep or not port.isdigit():
        return None
    return host.strip("[]"), int(port)


def reach(address: str, timeout: float = CONNECT_TIMEOUT) -> None:
    """Raise a one-line RuntimeError unless a Ray cluster (its GCS, or a Ray client server) answers at
    `address` within `timeout` seconds. `local` needs nothing; `auto` is first resolved as ray.init resolves
    it (RAY_ADDRESS, then the last `ray start` on this machine)."""
    if address == "local":
        return
    where = address
    if address == "auto":
        try:
            from ray._private.services import canonicalize_bootstrap_address  # as ray.init resolves it
        except ImportError:  # another Ray layout: ray.init resolves it itself
            return
        try:
            where = canonicalize_bootstrap_address("auto")
        except ConnectionError as e:
            raise RuntimeError(f"eval.address=auto found no Ray cluster: {last_line(e)}") from None
        except Exception:
            return
        if where is None:
            return
    parsed = _host_port(where)
    if parsed is None:
        return
    named = address if where == address else f"{address} ({where})"
    try:
        with socket.create_connection(parsed, timeout=timeout) as s:
            if os.environ.get("RAY_USE_TLS", "0").lower() not in ("0", "", "false"):
                return  # a TLS cluster: the handshake is Ray's
            s.settimeout(timeout)
            s.sendall(_H2_PREFACE)
            head = s.recv(9)
    except TimeoutError:
        raise RuntimeError(
            f"no Ray cluster answers at eval.address={named}: no reply within {timeout:g} s"
        ) from None
    except OSError as e:
        raise RuntimeError(f"no Ray cluster answers at eval.address={named}: {e.strerror or e}") from None
    if len(head) < 4 or head[3] != 4:  # not an HTTP/2 SETTINGS frame: not gRPC
        raise RuntimeError(
            f"eval.address={named} answers but is not a Ray cluster (it does not speak gRPC): give "
            "the head's GCS port (6379 unless `ray start --port` set another) or "
            "ray://HOST:10001 for the Ray client"
        )
