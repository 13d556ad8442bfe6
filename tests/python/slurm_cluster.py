"""A single-node Slurm of Debian's packages (munge, slurmctld, slurmd), started for a test.

Everything lives in one temporary directory: a munge key made here (mode 0400), munged's
socket, slurm.conf, the state, spool and log files.  The daemons run in the foreground as
children of this process (munged -F, slurmctld -D, slurmd -D), listen on free ports of
127.0.0.1 only, and are stopped by their PIDs in stop().  The system's configuration
(/etc/slurm, /etc/munge, /run/munge) is not read or touched: the clients find this cluster
through SLURM_CONF (see env()).
"""

import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time

PROGRAMS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel", "sinfo")


class SlurmUnavailable(Exception):
    """Slurm could not be started; the message says why (with the daemons' logs)."""


def missing_programs():
    return [p for p in PROGRAMS if shutil.which(p) is None and
            not os.path.exists(os.path.join("/usr/sbin", p))]


def _which(p):
    return shutil.which(p) or os.path.join("/usr/sbin", p)


def _free_ports(n):
    """n distinct free TCP ports of 127.0.0.1 (bound and released; Slurm binds them next)."""
    socks, ports = [], []
    try:
        for _ in range(n):
            s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            s.bind(("127.0.0.1", 0))
            socks.append(s)
            ports.append(s.getsockname()[1])
    finally:
        for s in socks:
            s.close()
    return ports


def _tail(path, n=40):
    try:
        with open(path, errors="replace") as fh:
            lines = fh.read().splitlines()
    except OSError as e:
        return "(no %s: %s)" % (path, e.strerror)
    return "\n".join("    " + line for line in lines[-n:])


class LocalSlurm:
    """start() -> the cluster is up (node idle); env() -> environment for sbatch/squeue/scancel
    and for the tool; stop() -> the daemons are gone (also after a failed start)."""

    def __init__(self, cpus=2, partition="test", base=None):
        self.cpus = cpus
        self.partition = partition
        # munged wants every directory above its socket searchable by all: not pytest's tmp_path
        self.root = tempfile.mkdtemp(prefix="sphfrac-slurm-", dir=base)
        os.chmod(self.root, 0o755)
        self.procs = {}            # name -> Popen
        self.conf = os.path.join(self.root, "slurm.conf")
        self.socket = os.path.join(self.root, "munge", "munge.socket")
        self.log = {n: os.path.join(self.root, "log", n + ".log")
                    for n in ("munged", "slurmctld", "slurmd")}

    # ------------------------------------------------------------ set-up
    def _write_files(self):
        r = self.root
        for d, mode in (("munge", 0o755), ("munge-key", 0o700), ("log", 0o755),
                        ("state", 0o755), ("spool", 0o755)):
            os.makedirs(os.path.join(r, d), exist_ok=True)
            os.chmod(os.path.join(r, d), mode)
        key = os.path.join(r, "munge-key", "munge.key")
        with open(key, "wb") as fh:
            fh.write(os.urandom(1024))
        os.chmod(key, 0o400)        # munged refuses a key readable by others
        self.key = key
        user = _user_name()
        ctld_port, slurmd_port = _free_ports(2)
        self.ports = (ctld_port, slurmd_port)
        conf = """\
# written by tests/python/slurm_cluster.py: a single-node Slurm inside %(r)s
ClusterName=sphfractest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=%(ctld_port)d
SlurmdPort=%(slurmd_port)d
SlurmUser=%(user)s
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=%(sock)s
CredType=cred/munge
StateSaveLocation=%(r)s/state
SlurmdSpoolDir=%(r)s/spool
SlurmctldPidFile=%(r)s/slurmctld.pid
SlurmdPidFile=%(r)s/slurmd.pid
SlurmctldLogFile=%(ctld_log)s
SlurmdLogFile=%(slurmd_log)s
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
ReturnToService=2
SlurmdParameters=config_overrides
KillWait=10
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=%(cpus)d State=UNKNOWN
PartitionName=%(part)s Nodes=localhost Default=YES MaxTime=INFINITE State=UP
""" % {"r": r, "ctld_port": ctld_port, "slurmd_port": slurmd_port, "user": user,
       "sock": self.socket, "ctld_log": self.log["slurmctld"], "slurmd_log": self.log["slurmd"],
       "cpus": self.cpus, "part": self.partition}
        with open(self.conf, "w") as fh:
            fh.write(conf)

    def env(self, base=None):
        env = dict(os.environ if base is None else base)
        env["SLURM_CONF"] = self.conf
        return env

    def _spawn(self, name, argv):
        out = open(os.path.join(self.root, "log", name + ".out"), "w")
        try:
            self.procs[name] = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT,
                                                stdin=subprocess.DEVNULL, env=self.env(),
                                                cwd=self.root)
        finally:
            out.close()

    def _logs(self):
        parts = []
        for name in ("munged", "slurmctld", "slurmd"):
            parts.append("--- %s (%s):\n%s" % (name, self.log[name], _tail(self.log[name])))
            outp = os.path.join(self.root, "log", name + ".out")
            if os.path.exists(outp) and os.path.getsize(outp):
                parts.append("--- %s stdout/stderr:\n%s" % (name, _tail(outp)))
        return "\n".join(parts)

    def _check_alive(self, what):
        for name, p in self.procs.items():
            if p.poll() is not None:
                raise SlurmUnavailable("%s exited with code %s while %s\n%s"
                                       % (name, p.returncode, what, self._logs()))

    def _wait(self, what, ok, timeout):
        t0 = time.time()
        while time.time() - t0 < timeout:
            self._check_alive(what)
            if ok():
                return time.time() - t0
            time.sleep(0.25)
        raise SlurmUnavailable("timed out after %.0f s %s\n%s" % (timeout, what, self._logs()))

    def run(self, *argv, check=True, timeout=60):
        p = subprocess.run(list(argv), env=self.env(), stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, universal_newlines=True, timeout=timeout)
        if check and p.returncode != 0:
            raise SlurmUnavailable("%s failed (%d): %s%s" % (" ".join(argv), p.returncode,
                                                           p.stdout, p.stderr))
        return p

    def start(self, timeout=60):
        """Start munged, slurmctld and slurmd; returns once the node takes jobs."""
        try:
            self._write_files()
            self._spawn("munged", [_which("munged"), "-F", "--key-file", self.key,
                                   "--socket", self.socket, "--log-file", self.log["munged"],
                                   "--pid-file", os.path.join(self.root, "munge", "munged.pid"),
                                   "--seed-file", os.path.join(self.root, "munge-key", "seed"),
                                   "--num-threads", "2"])
            self._wait("starting munged", lambda: os.path.exists(self.socket), timeout)
            self._spawn("slurmctld", [_which("slurmctld"), "-D", "-f", self.conf, "-i"])
            self._wait("starting slurmctld (scontrol ping)",
                       lambda: "UP" in self.run("scontrol", "ping", check=False).stdout, timeout)
            self._spawn("slurmd", [_which("slurmd"), "-D", "-f", self.conf, "-N", "localhost"])

            def idle():
                out = self.run("sinfo", "-h", "-N", "-o", "%t", check=False).stdout.strip()
                return out.startswith("idle") or out.startswith("mix")
            self._wait("waiting for the node to become idle (sinfo)", idle, timeout)
        except BaseException:
            self.stop()
            raise
        return self

    # ------------------------------------------------------------ tear-down
    def cancel_all(self, timeout=30):
        """scancel every job of this cluster and wait until the queue is empty (so that no
        slurmstepd or LAMMPS of a job outlives the daemons)."""
        ctld = self.procs.get("slurmctld")
        if ctld is None or ctld.poll() is not None:
            return
        try:
            self.run("scancel", "--me", check=False)
            t0 = time.time()
            while time.time() - t0 < timeout:
                if not self.run("squeue", "--me", "-h", check=False).stdout.strip():
                    return
                time.sleep(0.5)
        except (OSError, subprocess.TimeoutExpired):
            pass

    def stop(self):
        """Cancel the jobs left, then stop the daemons started here by their PIDs (SIGTERM,
        then SIGKILL); slurmd first."""
        self.cancel_all()
        for name in ("slurmd", "slurmctld", "munged"):
            p = self.procs.get(name)
            if p is None or p.poll() is not None:
                continue
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=15)

    def cleanup(self):
        self.stop()
        shutil.rmtree(self.root, ignore_errors=True)

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
        return False


def _user_name():
    import pwd
    return pwd.getpwuid(os.getuid()).pw_name
