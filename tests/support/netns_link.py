"""Two hosts on one machine for the tests: two network namespaces joined by a veth pair, made and
removed by the test itself (root). `robot` is .1 and `station` .2 of a private /24; dds_config()
writes a Cyclone DDS configuration for one side that speaks unicast to the other (no multicast),
over the veth link only (the module's dds_config, for any pair of addresses)."""
import os
import subprocess
import time


def _sh(*cmd):
    r = subprocess.run(list(cmd), capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), r.returncode, r.stderr.strip()))


def _add_namespace(ns):
    # Two tests that start at once on a fresh machine both create and mount /run/netns; the one
    # that loses that race fails once: try again.
    for attempt in range(5):
        try:
            return _sh("ip", "netns", "add", ns)
        except RuntimeError:
            if attempt == 4:
                raise
            time.sleep(0.2 * (attempt + 1))


def dds_config(path, own, peer):
    """A Cyclone DDS configuration for a host at address `own` that speaks unicast to `peer` (no
    multicast), over that interface only; written to path, which is returned."""
    with open(path, "w") as f:
        f.write(
            '<CycloneDDS xmlns="https://cdds.io/config"><Domain Id="any"><General><Interfaces>'
            '<NetworkInterface address="%s" multicast="false"/></Interfaces>'
            '<AllowMulticast>false</AllowMulticast></General><Discovery>'
            '<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20'
            '</MaxAutoParticipantIndex><Peers><Peer address="%s"/><Peer address="%s"/></Peers>'
            '</Discovery></Domain></CycloneDDS>' % (own, own, peer))
    return path


class Link:
    def __init__(self):
        tag = "%d" % (os.getpid() % 100000)
        self.robot, self.station = "bmnet%sr" % tag, "bmnet%ss" % tag
        self.dev = {self.robot: "bm%sr" % tag, self.station: "bm%ss" % tag}
        net = 10 + os.getpid() % 200
        self.ip = {self.robot: "10.231.%d.1" % net, self.station: "10.231.%d.2" % net}
        for ns in (self.robot, self.station):
            _add_namespace(ns)
        _sh("ip", "link", "add", self.dev[self.robot], "netns", self.robot, "type", "veth",
            "peer", "name", self.dev[self.station], "netns", self.station)
        for ns in (self.robot, self.station):
            _sh("ip", "-n", ns, "addr", "add", self.ip[ns] + "/24", "dev", self.dev[ns])
            _sh("ip", "-n", ns, "link", "set", self.dev[ns], "up")
            _sh("ip", "-n", ns, "link", "set", "lo", "up")

    def exec(self, ns, argv):
        """argv run inside namespace ns."""
        return ["ip", "netns", "exec", ns] + list(argv)

    def set_up(self, up):
        """Partition (False) or join (True) the two hosts: the robot side's end of the pair."""
        _sh("ip", "-n", self.robot, "link", "set", self.dev[self.robot], "up" if up else "down")

    def dds_config(self, ns, path):
        other = [ip for n, ip in self.ip.items() if n != ns][0]
        return dds_config(path, self.ip[ns], other)

    def close(self):
        for ns in (self.robot, self.station):
            subprocess.run(["ip", "netns", "del", ns], stderr=subprocess.DEVNULL)


class TapLink:
    """The other kind of link: a network namespace on the host holding a tap device (host_ip, .2)
    for a user-mode Linux guest (guest_ip, .1, its vec0: tests/hil/run_in_uml.sh --tap), for what
    only the guest's kernel has (tc netem). exec() runs in the namespace; the guest is booted there
    too, so the link reaches nothing else."""

    def __init__(self):
        tag = "%d" % (os.getpid() % 100000)
        self.ns, self.tap = "bmnet%st" % tag, "bm%st" % tag
        net = 10 + os.getpid() % 200
        self.guest_ip, self.host_ip = "10.231.%d.1" % net, "10.231.%d.2" % net
        _add_namespace(self.ns)
        _sh("ip", "-n", self.ns, "tuntap", "add", "dev", self.tap, "mode", "tap")
        _sh("ip", "-n", self.ns, "addr", "add", self.host_ip + "/24", "dev", self.tap)
        for dev in (self.tap, "lo"):
            _sh("ip", "-n", self.ns, "link", "set", dev, "up")

    def exec(self, argv):
        return ["ip", "netns", "exec", self.ns] + list(argv)

    def close(self):
        subprocess.run(["ip", "netns", "del", self.ns], stderr=subprocess.DEVNULL)
