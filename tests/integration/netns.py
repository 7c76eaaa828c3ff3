"""A private test network inside the sandbox: one network namespace per host, each joined by a
veth pair to a bridge that lives in a namespace of its own (the switch), so nothing is added to
the machine's own namespace. Everything is removed by `destroy()` (also called for leftovers of
an earlier, killed run before creating). Needs root and iproute2; `drop()` needs iptables."""

import pathlib
import shutil
import subprocess


def _run(*argv, check=True):
    done = subprocess.run([*map(str, argv)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, argv))}: {done.stderr.strip()}")
    return done


def available():
    """Why a test network cannot be made here, or None when it can."""
    if shutil.which("ip") is None:
        return "iproute2 (ip) is not installed"
    probe = "reloc-probe-ns"
    _run("ip", "netns", "del", probe, check=False)
    if _run("ip", "netns", "add", probe, check=False).returncode != 0:
        return "cannot create network namespaces (needs root)"
    _run("ip", "netns", "del", probe, check=False)
    return None


class TestNetwork:
    """Hosts 10.<a>.<b>.1 ... on a /24; `tag` (short) keeps names unique per test domain."""

    def __init__(self, tag, hosts, subnet):
        self.tag = tag
        self.hosts = list(hosts)
        self.subnet = subnet  # e.g. "10.231.21", hosts get .1, .2, ...
        self.switch = f"{tag}-sw"

    def ns(self, host):
        return f"{self.tag}-{host}"

    def address(self, host):
        return f"{self.subnet}.{self.hosts.index(host) + 1}"

    def exec_prefix(self, host):
        return ("ip", "netns", "exec", self.ns(host))

    def _veth(self, host):
        i = self.hosts.index(host)
        return f"{self.tag}h{i}", f"{self.tag}s{i}"  # host end, switch end (<= 15 chars)

    def create(self):
        self.destroy()
        _run("ip", "netns", "add", self.switch)
        sw = ("ip", "-n", self.switch)
        _run(*sw, "link", "add", "br0", "type", "bridge")
        _run(*sw, "link", "set", "br0", "up")
        _run(*sw, "link", "set", "lo", "up")
        for host in self.hosts:
            ns = self.ns(host)
            inner, outer = self._veth(host)
            _run("ip", "netns", "add", ns)
            _run("ip", "-n", ns, "link", "set", "lo", "up")
            _run("ip", "-n", ns, "link", "add", inner, "type", "veth", "peer", "name", outer,
                 "netns", self.switch)
            _run("ip", "-n", ns, "addr", "add", f"{self.address(host)}/24", "dev", inner)
            _run("ip", "-n", ns, "link", "set", inner, "up")
            # Multicast (the LAN profile's discovery) goes out of the host's only interface.
            _run("ip", "-n", ns, "route", "add", "224.0.0.0/4", "dev", inner)
            _run(*sw, "link", "set", outer, "master", "br0")
            _run(*sw, "link", "set", outer, "up")

    def name_hosts(self):
        """Lets every host resolve the others by name (as a compose network's DNS does):
        `ip netns exec` mounts /etc/netns/NS/hosts over /etc/hosts."""
        lines = ["127.0.0.1 localhost"] + [f"{self.address(h)} {h}" for h in self.hosts]
        for host in self.hosts:
            folder = pathlib.Path("/etc/netns") / self.ns(host)
            folder.mkdir(parents=True, exist_ok=True)
            (folder / "hosts").write_text("\n".join(lines) + "\n")

    def cut(self, host, down):
        """Takes the host's link down (down=True) or back up, at the switch."""
        _, outer = self._veth(host)
        _run("ip", "-n", self.switch, "link", "set", outer, "down" if down else "up")

    def drop(self, host, probability):
        """Drops this share of the host's incoming and outgoing packets at random (iptables
        statistic match); probability 0 removes the rules."""
        prefix = self.exec_prefix(host)
        for chain in ("INPUT", "OUTPUT"):
            _run(*prefix, "iptables", "-F", chain)
            if probability > 0:
                _run(*prefix, "iptables", "-A", chain, "!", "-o" if chain == "OUTPUT" else "-i",
                     "lo", "-m", "statistic", "--mode", "random", "--probability",
                     f"{probability:.3f}", "-j", "DROP")

    def sent_bytes(self, host):
        """Bytes the host has sent through its link (its veth end's tx counter)."""
        inner, _ = self._veth(host)
        done = _run(*self.exec_prefix(host), "cat", f"/sys/class/net/{inner}/statistics/tx_bytes")
        return int(done.stdout.strip())

    def destroy(self):
        # A process left in a namespace would keep it alive after `ip netns del`: kill first.
        for host in self.hosts:
            pids = _run("ip", "netns", "pids", self.ns(host), check=False).stdout.split()
            for pid in pids:
                _run("kill", "-9", pid, check=False)
        for host in self.hosts:
            _run("ip", "netns", "del", self.ns(host), check=False)
            shutil.rmtree(pathlib.Path("/etc/netns") / self.ns(host), ignore_errors=True)
        _run("ip", "netns", "del", self.switch, check=False)

    def leftovers(self):
        """Namespaces of this network that still exist."""
        listed = _run("ip", "netns", "list", check=False).stdout.split()
        names = {self.switch, *(self.ns(h) for h in self.hosts)}
        return sorted(n for n in listed if n in names)
