#!/usr/bin/env python3
"""Holds a fleet's waits on a running kenning: ROBOTS robots, each with its
own token and its own pending prompt, long-polling it (GET
/v1/prompts/{id}?wait=WAIT, again as soon as one returns), and STREAMS event
streams (GET /v1/events), each on its own connection, for SECONDS.

Prints "ready" once every wait is held, then at the end one line of JSON:
the polls answered, the polls refused (by status) and the stream bytes read.
Standard library only (asyncio), so it can hold thousands of connections.

  bench/waits_hold.py URL ADMIN_TOKEN [--robots 1000] [--streams 50]
                      [--seconds 30] [--wait 30] [--dim 1280]
"""
import argparse
import asyncio
import json
import random
import sys
import urllib.parse


async def request(host, port, method, path, token, body=None):
    reader, writer = await asyncio.open_connection(host, port)
    data = b"" if body is None else json.dumps(body).encode()
    head = (f"{method} {path} HTTP/1.1\r\nHost: {host}\r\nAuthorization: Bearer {token}\r\n"
            f"Content-Type: application/json\r\nContent-Length: {len(data)}\r\n"
            "Connection: close\r\n\r\n")
    writer.write(head.encode() + data)
    await writer.drain()
    raw = await reader.read()
    writer.close()
    status = int(raw.split(b" ", 2)[1])
    payload = raw.split(b"\r\n\r\n", 1)[1]
    return status, payload


async def long_poll(host, port, token, prompt, wait, stats, stop):
    reader, writer = await asyncio.open_connection(host, port)
    head = (f"GET /v1/prompts/{prompt}?wait={wait} HTTP/1.1\r\nHost: {host}\r\n"
            f"Authorization: Bearer {token}\r\n\r\n").encode()
    try:
        while not stop.is_set():
            writer.write(head)
            await writer.drain()
            status_line = await reader.readline()
            status = int(status_line.split(b" ", 2)[1])
            headers = {}
            while True:
                line = await reader.readline()
                if line in (b"\r\n", b""):
                    break
                k, _, v = line.decode().partition(":")
                headers[k.strip().lower()] = v.strip()
            if headers.get("transfer-encoding") == "chunked":
                while True:
                    size = int((await reader.readline()).strip(), 16)
                    await reader.readexactly(size + 2)
                    if size == 0:
                        break
            else:
                await reader.readexactly(int(headers.get("content-length", "0")))
            key = "answered" if status == 200 else str(status)
            stats[key] = stats.get(key, 0) + 1
            if status != 200 or headers.get("connection") == "close":
                break
    except (ConnectionError, asyncio.IncompleteReadError, ValueError) as e:
        stats["broken"] = stats.get("broken", 0) + 1
    finally:
        writer.close()


async def stream(host, port, token, stats, stop):
    reader, writer = await asyncio.open_connection(host, port)
    writer.write((f"GET /v1/events HTTP/1.1\r\nHost: {host}\r\n"
                  f"Authorization: Bearer {token}\r\n\r\n").encode())
    await writer.drain()
    try:
        while not stop.is_set():
            chunk = await reader.read(65536)
            if not chunk:
                stats["streams_closed"] = stats.get("streams_closed", 0) + 1
                break
            stats["stream_bytes"] = stats.get("stream_bytes", 0) + len(chunk)
    finally:
        writer.close()


async def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("url")
    ap.add_argument("admin_token")
    ap.add_argument("--robots", type=int, default=1000)
    ap.add_argument("--streams", type=int, default=50)
    ap.add_argument("--seconds", type=float, default=30)
    ap.add_argument("--wait", type=int, default=30)
    ap.add_argument("--dim", type=int, default=1280)
    a = ap.parse_args()
    u = urllib.parse.urlparse(a.url)
    host, port = u.hostname, u.port
    rng = random.Random(7)

    async def make_token(role, name):
        status, body = await request(host, port, "POST", "/v1/tokens", a.admin_token,
                                     {"name": name, "role": role})
        if status != 201:
            sys.exit(f"waits_hold: POST /v1/tokens answered {status}: {body[:200]!r}")
        return json.loads(body)["token"]

    robots = []
    for i in range(a.robots):
        name = f"fleet-{i}"
        token = await make_token("robot", name)
        frame = {"robot": name, "session": "hold", "embedding": [rng.gauss(0, 1) for _ in range(a.dim)]}
        status, body = await request(host, port, "POST", "/v1/assess", token, frame)
        prompt = json.loads(body).get("prompt") if status == 200 else None
        if not prompt:
            sys.exit(f"waits_hold: robot {name}'s frame raised no prompt ({status}: {body[:200]!r})")
        robots.append((token, prompt["id"]))
    experts = [await make_token("expert", f"watcher-{i}") for i in range(a.streams)]

    stats, stop = {}, asyncio.Event()
    tasks = [asyncio.create_task(long_poll(host, port, t, p, a.wait, stats, stop)) for t, p in robots]
    tasks += [asyncio.create_task(stream(host, port, t, stats, stop)) for t in experts]
    await asyncio.sleep(2)  # the connections are opened and sent
    print("ready", flush=True)
    await asyncio.sleep(a.seconds)
    stop.set()
    for t in tasks:
        t.cancel()
    await asyncio.gather(*tasks, return_exceptions=True)
    print(json.dumps(stats), flush=True)


asyncio.run(main())
