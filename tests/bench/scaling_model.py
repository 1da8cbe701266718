#!/usr/bin/env python3
"""Discrete-event model of a hector study spread over H hosts (issue 18 item 4).

Not a measurement: a projection fed with measured numbers (docs/benchmarks.md, "Scaling over
hosts"), so that where the study stops scaling can be read off before the hosts exist. Every
input is a command-line option whose default is the measured value it stands for.

What is modelled
  * Hosts: H hosts of C cores. Each host runs one replica of each service (trim, engine,
    emissions) with --threads C; the three share the host's C cores (a FIFO pool of C cores).
    A request of p points is split over min(p, C) cores (the compute pool of `--threads`).
  * The orchestrator: one process on host 0 running the study's jobs K at a time (the study's
    `concurrency`). Each request costs it `orch_request_us` of CPU on one thread (encode, send,
    take the reply, decode; the request client's per-request cost measured by hector-rpc-bench at
    64 in flight), serialized: the orchestrator is a single FIFO server.
  * The network: every request and reply crosses host 0's link (bytes / bandwidth, FIFO), plus a
    one-way latency; replicas on host 0 are reached over loopback at the measured round trip.
  * The client's choice: the replica of the service with the fewest requests in flight.
  * Discovery: a start-up cost before the first request, t0 + k * n^2 for n participants
    (simple discovery: every participant matches every other one's endpoints), fitted to the
    measured ready time of 12 participants; with a discovery server, t0 + k_ds * n.
  * A job (mission): the sequential schedule — per fuel iteration, per flight segment k, trim k
    (1 point) in flight beside engine k - 1, each pair waiting for the previous one; the idle
    points once per run — then the emissions batches (16 points, all in flight); or the parallel schedule — per iteration every
    trim batch (16 points) at once, each reply's engine batch at once.
Counts per PATM-like job (633 trim, 637 engine, 1065 emissions points over 3 iterations) are the
PATM's own provenance (the idle engine points are requested once per run since issue 18).

  scaling_model.py [--hosts 1,2,8,32,128] [--study sweep|payload-range] [--schedule sequential|parallel]
  scaling_model.py --validate   # the measured 1-host rows the model must reproduce
"""
import argparse
import heapq
import itertools


class Pool:
    """A FIFO pool of `n` identical servers (cores, or the orchestrator's single thread)."""

    def __init__(self, n):
        self.free_at = [0.0] * n
        heapq.heapify(self.free_at)
        self.busy = 0.0

    def run(self, ready, duration):
        start = max(ready, heapq.heappop(self.free_at))
        end = start + duration
        heapq.heappush(self.free_at, end)
        self.busy += duration
        return end


class Model:
    """Event-driven: every stage of every request is an event processed in time order, so the
    FIFO pools serve the jobs' requests interleaved as they arrive."""

    def __init__(self, a, hosts, replicas_per_host=1):
        self.a = a
        self.hosts = hosts
        self.cores = [Pool(a.cores) for _ in range(hosts)]
        self.orch = Pool(1)
        self.link = Pool(1)
        self.cost_s = {"trim": a.trim_us * 1e-6, "engine": a.engine_us * 1e-6,
                       "emissions": a.chain_us * 1e-6}
        self.replicas = {s: [[h, 0] for h in range(hosts) for _ in range(replicas_per_host)]
                         for s in self.cost_s}
        self.requests = 0
        self.events = []
        self.seq = itertools.count()
        self.now = 0.0

    def at(self, t, fn):
        heapq.heappush(self.events, (t, next(self.seq), fn))

    def run(self):
        while self.events:
            self.now, _, fn = heapq.heappop(self.events)
            fn()
        return self.now

    def orch_run(self, duration):
        """Orchestrator work: one thread (the FIFO `orch`), on one of host 0's cores too."""
        self.cores[0].run(self.now, duration)
        return self.orch.run(self.now, duration)

    def request(self, service, points, on_reply):
        """Sends a request now; on_reply() runs when its reply is in the caller's hands."""
        a = self.a
        self.requests += 1
        half = a.orch_request_us * 1e-6 / 2

        def sent():
            rep = min(self.replicas[service], key=lambda r: r[1])
            rep[1] += 1
            host = rep[0]
            if host == 0:
                arrive = self.now + a.rtt_us * 1e-6 / 2
            else:
                arrive = self.link.run(self.now, a.request_bytes * points / a.bandwidth_Bps) + a.latency_us * 1e-6

            def compute():
                share = min(points, a.cores)
                per_core = self.cost_s[service] * points / share
                # the server's own per-request work (take, decode, encode, write) on one core
                self.cores[host].run(self.now, a.server_request_us * 1e-6)
                done = max(self.cores[host].run(self.now, per_core) for _ in range(share))

                def computed():
                    rep[1] -= 1
                    if host == 0:
                        self.at(self.now + a.rtt_us * 1e-6 / 2, received)
                    else:
                        self.at(self.now + a.latency_us * 1e-6, lambda: self.at(
                            self.link.run(self.now, a.reply_bytes * points / a.bandwidth_Bps), received))

                self.at(done, computed)

            self.at(arrive, compute)

        def received():
            self.at(self.orch_run(half), on_reply)

        self.at(self.orch_run(half), sent)

    def start_job(self, a, on_done):
        """A job as a generator of request waves: each wave's requests are in flight together."""
        def waves():
            for _ in range(a.passes):
                yield from mission()

        def mission():
            if a.schedule == "sequential" or a.iterations == 1:
                # Per flight segment k one wave: trim k beside engine k - 1 (the mass one segment
                # behind, docs/models/mission.md); a one-iteration run (the payload-range passes)
                # is the strict order whatever the schedule: trim k, then engine k. The idle
                # points (engine - trim points) once per run, in batches of 16 beside the first
                # trim.
                strict = a.iterations == 1
                flights = int(round(a.trim_points / a.iterations))
                idle = max(0, int(round(a.engine_points - a.trim_points)))
                idle_wave = [("engine", min(16, idle - i)) for i in range(0, idle, 16)]
                for it in range(a.iterations):
                    for j in range(flights):
                        first = idle_wave if it == 0 and j == 0 else []
                        if strict:
                            yield [("trim", 1)] + first
                            yield [("engine", 1)]
                        else:
                            yield [("trim", 1)] + ([("engine", 1)] if j > 0 else []) + first
                    if not strict:
                        yield [("engine", 1)]
            else:
                for _ in range(a.iterations):
                    batches = max(1, round(a.trim_points / a.iterations / 16))
                    yield [("trim", 16)] * batches
                    idle = max(0, round((a.engine_points - a.trim_points) / a.iterations / 16))
                    yield [("engine", 16)] * (batches + idle)
            batches = round(a.emissions_points / 16)
            if batches:
                yield [("emissions", 16)] * batches

        gen = waves()

        def next_wave():
            wave = next(gen, None)
            if wave is None:
                on_done()
                return
            left = [len(wave)]

            def one_back():
                left[0] -= 1
                if left[0] == 0:
                    next_wave()

            for service, points in wave:
                self.request(service, points, one_back)

        next_wave()


def discovery(a, hosts):
    """(ready time s, discovery messages) for the study's participants.

    Every participant has to learn every other one's participant and endpoint announcements:
    each one processes O(n) announcements in parallel with the others, so the ready time grows
    ~linearly (fitted to the one measurement, 12 participants ready 2.12 s after the launch,
    1.5 s of it process start-up); the messages on the network grow as n^2 (simple discovery:
    every participant's endpoints to every other one) or pass through the one server, which sends
    each client the others' endpoints (n^2 messages, all from one process).
    """
    n = 4 * hosts + 1  # three services and an orchestrator per host, plus the client
    messages = n * (n - 1) * (1 + a.endpoints_per_participant)
    if a.discovery == "server":
        return a.discovery_t0_s + a.discovery_k_server_s * n, messages
    return a.discovery_t0_s + a.discovery_k_s * n, messages


def run_study(a, hosts, replicas_per_host=1):
    """Wall time of the study's jobs (after discovery) and the model, on `hosts` hosts."""
    m = Model(a, hosts, replicas_per_host)
    pending = [a.jobs]

    def launch():
        if pending[0] == 0:
            return
        pending[0] -= 1
        m.start_job(a, launch)  # a finished job frees its slot for the next

    for _ in range(min(a.concurrency, a.jobs)):
        m.at(0.0, launch)
    return m.run(), m


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--hosts", default="1,2,8,32,128")
    p.add_argument("--cores", type=int, default=2, help="cores per host")
    p.add_argument("--study", choices=["sweep", "payload-range"], default="sweep")
    p.add_argument("--jobs", type=int, default=0, help="jobs of the study (default: 200 sweep missions, 11 payload-range points)")
    p.add_argument("--concurrency", type=int, default=0, help="jobs at once (default: 8 x hosts)")
    p.add_argument("--schedule", choices=["sequential", "parallel"], default="sequential")
    p.add_argument("--discovery", choices=["simple", "server"], default="simple")
    # measured inputs (docs/benchmarks.md; make bench, hector-rpc-bench, the discovery bench)
    p.add_argument("--trim-us", type=float, default=387.0, help="warm trim, make bench (f08b90e)")
    p.add_argument("--engine-us", type=float, default=40.2, help="warm engine point, make bench (f08b90e)")
    p.add_argument("--chain-us", type=float, default=292.0, help="warm reactor chain, make bench (f08b90e)")
    p.add_argument("--rtt-us", type=float, default=136.0, help="loopback round trip, 1 in flight (make bench, f08b90e)")
    p.add_argument("--orch-request-us", type=float, default=108.0,
                   help="orchestrator CPU per request, measured in the 200-mission sweep of make "
                        "bench-hosts (f08b90e, 1 replica: 28.9 s for 200 x 1336 requests); "
                        "hector-rpc-bench's 28.4 us (35,217 requests/s at 64 in flight) is the floor")
    p.add_argument("--server-request-us", type=float, default=28.4,
                   help="service CPU per request (taken as the client's: same decode/encode work)")
    p.add_argument("--latency-us", type=float, default=100.0, help="one-way LAN latency (assumed)")
    p.add_argument("--bandwidth-Bps", type=float, default=125e6, help="host 0's link (1 Gb/s, assumed)")
    p.add_argument("--request-bytes", type=float, default=120.0, help="per point (TrimPointRequest + header share)")
    p.add_argument("--reply-bytes", type=float, default=420.0, help="per point (an engine point result)")
    p.add_argument("--discovery-t0-s", type=float, default=1.5, help="process start + one discovery round")
    p.add_argument("--discovery-k-s", type=float, default=0.052,
                   help="simple discovery per participant: (2.12 s - 1.5 s) / 12 (3 hosts x 4)")
    p.add_argument("--endpoints-per-participant", type=int, default=16,
                   help="readers and writers a hector participant announces (request/reply pairs, status)")
    p.add_argument("--discovery-k-server-s", type=float, default=0.075,
                   help="discovery server per participant: (2.41 s - 1.5 s) / 12")
    p.add_argument("--validate", action="store_true")
    a = p.parse_args()
    if not a.jobs:
        a.jobs = 200 if a.study == "sweep" else 11
    # a sweep job: one PATM (its provenance at f08b90e: 633 trim, 637 engine — the idle points once
    # per run — and 1065 emissions points over 3 fuel iterations). A payload-range job: one of the paper study's 11 points, whose 4 missions
    # (shortest, first guess, two secant steps) run one after the other; 2910 trim / 6078 engine
    # points over its 44 missions, no emissions.
    if a.study == "sweep":
        a.trim_points, a.engine_points, a.emissions_points, a.iterations, a.passes = 633, 637, 1065, 3, 1
    else:
        a.trim_points, a.engine_points, a.emissions_points, a.iterations, a.passes = 66, 138, 0, 1, 4

    if a.validate:
        # The one-host rows to hold against a measurement (docs/benchmarks.md, "Speed"): the
        # 12-mission PATM sweep (data/studies/patm-sweep.textproto) on ONE 2-core host,
        # concurrency 8, 1 and 2 replicas per service.
        a.jobs, a.concurrency = 12, 8
        for reps in (1, 2):
            t, m = run_study(a, 1, reps)
            print(f"12-mission sweep, 1 host, {reps} replica(s) of each service: model {t:.2f} s; "
                  f"cores busy {m.cores[0].busy:.1f} s·core, {m.requests} requests")
        return

    base = None
    print(f"{a.study}, {a.jobs} jobs x {a.passes} mission(s), {a.schedule} schedule, {a.cores} cores per host, "
          f"discovery {a.discovery}")
    print("| hosts | concurrency | study | speed-up | discovery ready | discovery messages | orchestrator busy | host-0 link busy | cores busy |")
    print("|---|---|---|---|---|---|---|---|---|")
    for h in [int(x) for x in a.hosts.split(",")]:
        conc = a.concurrency or 8 * h
        b = argparse.Namespace(**vars(a))
        b.concurrency = conc
        t, m = run_study(b, h)
        d, msgs = discovery(a, h)
        if base is None:
            base = t
        cores_busy = sum(c.busy for c in m.cores) / (h * a.cores * t)
        print(f"| {h} | {conc} | {t:.1f} s | {base / t:.1f}x | {d:.1f} s | {msgs:,} | {100 * m.orch.busy / t:.0f} % | "
              f"{100 * m.link.busy / t:.0f} % | {100 * cores_busy:.0f} % |")


if __name__ == "__main__":
    main()
