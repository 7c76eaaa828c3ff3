"""docker/docker-compose.yml, checked without a Docker engine (these machines have none).

Statically: `docker-compose config` accepts it; every service runs an executable the build makes
(or fast-discovery-server) with flags that executable accepts, on files the image ships; every stage has a
healthcheck and a restart policy; the environment variables choose scenario, change ratio and
seed; the runtime stage of docker/Dockerfile installs the libraries the executables need.

Run: every service's command, environment and healthcheck, as the compose file states them, in
a network namespace of its own named like the service (names resolve as on a compose network),
over UDP through the discovery service. The pipeline completes, every stage reports healthy
while it runs, and the estimates equal the in-process layout's. The same with the LAN override
(multicast, no server) and with the secure override (DDS Security, each service given only its
own identity's files at the paths it mounts them, discovery by unicast to the named peers).
What remains untested: the image build itself and Docker's own networking, restart and
healthcheck machinery."""

import json
import os
import pathlib
import re
import shutil
import subprocess
import time
import unittest

import netns
from harness import BIN_DIR, DOMAIN, SOURCE_DIR, PipelineTestCase, read_viewpoints, skip_unless

COMPOSE = SOURCE_DIR / "docker" / "docker-compose.yml"
COMPOSE_LAN = SOURCE_DIR / "docker" / "compose.lan.yml"
COMPOSE_SECURE = SOURCE_DIR / "docker" / "compose.secure.yml"
MAKE_KEYSTORE = SOURCE_DIR / "scripts" / "make-keystore"
KEYSTORE_MOUNT = "/etc/reloc/keystore"  # where compose.secure.yml mounts a stage's keystore files
IDENTITIES = tuple(line.split()[0] for line in
                   (SOURCE_DIR / "common" / "security" / "identities.txt").read_text().splitlines()
                   if line.strip() and not line.startswith("#"))
# The keystore identity an executable runs as (DefaultIdentity, docs/security.md): its own name
# unless listed here.
IDENTITY_OF = {"sensor-simulator": "source"}
DOCKERFILE = SOURCE_DIR / "docker" / "Dockerfile"
IMAGE_PREFIX = "/opt/reloc"  # where the Dockerfile puts bin/ and share/
STAGES = ("simulator", "detector", "seif", "relocator-hybrid", "relocator-depth-first",
          "relocator-breadth-first", "evaluator")
SYSTEM_PYTHON = "/usr/bin/python3"  # Debian's, with python3-yaml (a docker-compose dependency)

WHY_NOT_STATIC = ("docker-compose is not installed (scripts/setup installs it)"
                  if shutil.which("docker-compose") is None else None)
WHY_NOT_RUN = WHY_NOT_STATIC or netns.available()


# Flags a compose service may add to the pipeline description's command: the deployment's.
# (--robots and --members: a fleet and the replicas sharing it, chosen by variables; 1 by default.)
DEPLOYMENT_FLAGS = {"--change-ratio", "--seed", "--resume", "--timeout-s", "--robots", "--members"}


def flags(args):
    """A command's arguments as {flag: value}; a comma-separated list (--expect, --schemes) as a
    set, so that its order does not matter."""
    out, flag = {}, None
    for a in args:
        if a.startswith("--"):
            flag = a
            out[flag] = None
        elif flag is not None:
            out[flag] = frozenset(a.split(",")) if "," in a else a
    return out


def volumes(service):
    """A service's volumes as (source, target, mode), mode "rw" unless the file says "ro"."""
    out = []
    for volume in service.get("volumes", []):
        if isinstance(volume, str):
            parts = volume.split(":")
            out.append((parts[0], parts[1], parts[2] if len(parts) > 2 else "rw"))
        else:
            out.append((volume["source"], volume["target"],
                        "ro" if volume.get("read_only") else "rw"))
    return out


def compose_config(*overrides, **env):
    """The compose file (and override files) as `docker-compose config` resolves it, with these
    variables set."""
    files = []
    for path in (COMPOSE, *overrides):
        files += ["-f", str(path)]
    done = subprocess.run(["docker-compose", *files, "config"], capture_output=True, text=True,
                          env={**os.environ, **env}, timeout=60)
    if done.returncode != 0:
        raise AssertionError("docker-compose config: " + done.stderr)
    as_json = subprocess.run(
        [SYSTEM_PYTHON, "-c",
         "import json, sys, yaml; print(json.dumps(yaml.safe_load(sys.stdin)))"],
        input=done.stdout, capture_output=True, text=True, timeout=60)
    if as_json.returncode != 0:
        raise AssertionError("cannot read the config as YAML: " + as_json.stderr)
    return json.loads(as_json.stdout)


def in_build(path):
    """A path inside the image, as the build tree holds it."""
    return str(path).replace(IMAGE_PREFIX, str(BIN_DIR.parent), 1)


@skip_unless(WHY_NOT_STATIC)
class ComposeFileTest(PipelineTestCase):

    @classmethod
    def setUpClass(cls):
        if WHY_NOT_STATIC is None:
            cls.config = compose_config()

    def test_docker_compose_accepts_the_file(self):
        done = subprocess.run(["docker-compose", "-f", str(COMPOSE), "config", "-q"],
                              capture_output=True, text=True, timeout=60)
        self.assertEqual(done.returncode, 0, done.stderr)

    def test_the_pipeline_is_one_container_per_stage_plus_discovery(self):
        self.assertEqual(sorted(self.config["services"]), sorted((*STAGES, "discovery")))

    def test_every_service_runs_a_shipped_executable_with_flags_it_accepts(self):
        self.check_commands(self.config)

    def test_the_override_example_adds_a_relocator_the_others_wait_for(self):
        config = compose_config(SOURCE_DIR / "docker" / "compose.exhaustive.yml",
                                RELOC_SCHEMES="hybrid,depth-first,breadth-first,exhaustive")
        self.check_commands(config)
        command = config["services"]["relocator-exhaustive"]["command"]
        self.assertEqual(command[command.index("--scheme") + 1], "exhaustive")
        sim = config["services"]["simulator"]["command"]
        self.assertIn("exhaustive", sim[sim.index("--expect") + 1].split(","))
        self.assertIn("exhaustive", config["services"]["evaluator"]["command"][2].split(","))
        self.assertEqual(config["services"]["relocator-exhaustive"]["healthcheck"],
                         config["services"]["relocator-hybrid"]["healthcheck"])

    def test_the_foxglove_override_adds_the_bridge_published_on_loopback_only(self):
        config = compose_config(SOURCE_DIR / "docker" / "compose.foxglove.yml",
                                RELOC_FOXGLOVE_PORT="18765")
        self.check_commands(config)
        bridge = config["services"]["foxglove-bridge"]
        self.assertEqual(bridge["command"][0], "foxglove-bridge")
        self.assertEqual(bridge["healthcheck"], config["services"]["seif"]["healthcheck"])
        ports = bridge["ports"]
        self.assertEqual(len(ports), 1)
        port = ports[0]
        # docker-compose 1.x prints "127.0.0.1:18765:8765/tcp"; later ones a mapping.
        if isinstance(port, dict):
            self.assertEqual((port["host_ip"], str(port["published"]), port["target"]),
                             ("127.0.0.1", "18765", 8765))
        else:
            self.assertRegex(port, r"^127\.0\.0\.1:18765:8765")

    def test_the_lan_override_puts_every_stage_on_its_hosts_network_with_the_lan_profile(self):
        config = compose_config(COMPOSE_LAN, RELOC_DDS_INTERFACE="192.0.2.7")
        self.check_commands(config)
        for name in STAGES:
            service = config["services"][name]
            self.assertEqual(service["network_mode"], "host", name)
            self.assertEqual(service["ipc"], "host", name)  # shared memory between containers
            env = service["environment"]
            self.assertEqual(env["RELOC_DDS_PROFILE"], "lan", name)
            self.assertEqual(env["RELOC_DDS_INTERFACE"], "192.0.2.7", name)
            self.assertEqual(env["RELOC_DDS_DISCOVERY_SERVER"], "", name)
        # Without the interface the file does not resolve: the LAN profile needs it.
        self.assert_refused_without(COMPOSE_LAN, "RELOC_DDS_INTERFACE")

    def test_the_secure_override_mounts_each_stage_its_own_identity_and_the_ca_certificates(self):
        keystore = "/srv/reloc/keystore"
        config = compose_config(COMPOSE_SECURE, RELOC_KEYSTORE=keystore)
        self.check_commands(config)
        base = compose_config()
        for name in STAGES:
            service = config["services"][name]
            env = service["environment"]
            identity = IDENTITY_OF.get(service["command"][0], service["command"][0])
            self.assertIn(identity, IDENTITIES, name)
            self.assertEqual(env["RELOC_DDS_IDENTITY"], identity, name)
            self.assertEqual(env["RELOC_DDS_SECURITY"], KEYSTORE_MOUNT, name)
            # Exactly these keystore files, read-only, at the keystore's layout.
            from_keystore = {(source, target, mode) for source, target, mode in volumes(service)
                             if source.startswith(keystore)}
            self.assertEqual(from_keystore, {
                (f"{keystore}/ca/identity_ca.pem", f"{KEYSTORE_MOUNT}/ca/identity_ca.pem", "ro"),
                (f"{keystore}/ca/permissions_ca.pem", f"{KEYSTORE_MOUNT}/ca/permissions_ca.pem",
                 "ro"),
                (f"{keystore}/governance.p7s", f"{KEYSTORE_MOUNT}/governance.p7s", "ro"),
                (f"{keystore}/{identity}", f"{KEYSTORE_MOUNT}/{identity}", "ro")}, name)
            for source, _, _ in from_keystore:
                self.assertFalse(source.endswith(".key"), f"{name}: a CA key {source}")
                self.assertNotIn(source.rsplit("/", 1)[-1], set(IDENTITIES) - {identity}, name)
            # Nothing else mounted beyond the base file's (the evaluator's results).
            self.assertEqual(set(volumes(service)) - from_keystore,
                             set(volumes(base["services"][name])), name)
            # Discovery without the server (Fast DDS 2.9 has no secure discovery server): unicast
            # to every stage by its service name.
            self.assertEqual(env["RELOC_DDS_PROFILE"], "peers", name)
            self.assertTrue((SOURCE_DIR / "common" / "profiles" / "peers.xml").exists())
            self.assertEqual(env["RELOC_DDS_DISCOVERY_SERVER"], "", name)
            self.assertEqual(set(env["RELOC_DDS_PEERS"].split(",")), set(STAGES), name)
        self.assertEqual(volumes(config["services"]["discovery"]), [])
        # Without the keystore the file does not resolve.
        self.assert_refused_without(COMPOSE_SECURE, "RELOC_KEYSTORE")

    def assert_refused_without(self, override, variable):
        """docker-compose refuses the base file with `override` when `variable` is unset, and
        names it."""
        env = {k: v for k, v in os.environ.items() if k != variable}
        done = subprocess.run(["docker-compose", "-f", str(COMPOSE), "-f", str(override),
                               "config", "-q"], capture_output=True, text=True, timeout=60,
                              env=env)
        self.assertNotEqual(done.returncode, 0)
        self.assertIn(variable, done.stderr)

    def test_the_services_start_the_pipeline_descriptions_processes(self):
        """The compose file is held equal to pipelines/default.textproto (reloc-plan): one service
        a process, each running the plan's command; beyond it only the deployment's own flags
        (the variables' change ratio and seed, the source's --resume, the evaluator's timeout)."""
        # The image's files as the build tree holds them (reloc-plan reads the scenario).
        plan = self.plan("/results", scenario=in_build(f"{IMAGE_PREFIX}/share/reloc/scenarios/"
                                                        "paper.textproto"))
        services = {n: [in_build(a) if a.startswith(IMAGE_PREFIX) else a for a in s["command"]]
                    for n, s in self.config["services"].items() if n != "discovery"}
        self.assertEqual(len(services), len(plan), sorted(services))
        for p in plan:
            want = flags(p["args"])
            found = [n for n, c in services.items()
                     if c[0] == p["executable"] and all(flags(c[1:]).get(f) == v
                                                        for f, v in want.items())]
            self.assertEqual(len(found), 1, f"{p['name']}: {p['executable']} {want} in {services}")
            extra = set(flags(services[found[0]][1:])) - set(want)
            self.assertLessEqual(extra, DEPLOYMENT_FLAGS, f"{found[0]}: {extra}")
            del services[found[0]]

    def test_variables_make_a_fleet_and_replicas_that_share_it(self):
        config = compose_config(RELOC_ROBOTS="16", RELOC_SEIF_REPLICAS="2",
                                RELOC_RELOCATOR_REPLICAS="3")
        services = config["services"]
        sim = services["simulator"]["command"]
        self.assertEqual(sim[sim.index("--robots") + 1], "16")
        for name, replicas in (("detector", 1), ("seif", 2), ("relocator-hybrid", 3),
                               ("relocator-breadth-first", 3)):
            command = services[name]["command"]
            self.assertEqual(int(services[name]["deploy"]["replicas"]), replicas, name)
            self.assertEqual(command[command.index("--members") + 1], str(replicas), name)
            self.assertNotIn("--instance", command, name)  # each names itself (HOSTNAME-PID)
            self.assertNotIn("container_name", services[name], name)

    def check_commands(self, config):
        for name, service in config["services"].items():
            command = service["command"]
            if command[0] == "fast-discovery-server":  # fastdds-tools
                self.assertIsNotNone(shutil.which(command[0]), name)
                self.assertEqual(service.get("stop_signal"), "SIGINT", name)
                continue
            executable = BIN_DIR / command[0]
            self.assertTrue(executable.exists(), f"{name}: {command[0]} is not built")
            code, help_text = self.run_tool(command[0], "--help")
            self.assertEqual(code, 0, help_text)
            for flag in (a for a in command[1:] if a.startswith("--")):
                self.assertRegex(help_text, rf"(?m)^\s+{re.escape(flag)}\b",
                                 f"{name}: {command[0]} has no flag {flag}")
            for path in (a for a in command[1:] if a.startswith(IMAGE_PREFIX)):
                self.assertTrue(os.path.exists(in_build(path)), f"{name}: {path} is not shipped")

    def test_every_stage_has_a_healthcheck_and_a_restart_policy(self):
        for name in STAGES:
            service = self.config["services"][name]
            self.assertIn("test", service.get("healthcheck", {}), name)
            self.assertEqual(service.get("restart"), "on-failure", name)
            self.assertEqual(service["depends_on"]["discovery"]["condition"], "service_healthy")
        self.assertIn("test", self.config["services"]["discovery"]["healthcheck"])

    def test_every_service_uses_one_image_the_dockerfile_builds(self):
        images = {s["image"] for s in self.config["services"].values()}
        self.assertEqual(len(images), 1, images)
        build = self.config["services"]["discovery"]["build"]
        self.assertTrue((SOURCE_DIR / build["dockerfile"]).samefile(DOCKERFILE))
        self.assertIn("COPY --from=build /opt/reloc /opt/reloc", DOCKERFILE.read_text())

    def test_the_profile_the_stages_use_is_a_shipped_one(self):
        for name in STAGES:
            profile = self.config["services"][name]["environment"]["RELOC_DDS_PROFILE"]
            self.assertTrue((SOURCE_DIR / "common" / "profiles" / f"{profile}.xml").exists())

    def test_variables_choose_scenario_change_ratio_seed_and_schemes(self):
        config = compose_config(RELOC_SCENARIO="paper-loose", RELOC_CHANGE_RATIO="0.7",
                                RELOC_SEED="3", RELOC_RESULTS="/tmp/somewhere")
        sim = config["services"]["simulator"]["command"]
        self.assertIn(f"{IMAGE_PREFIX}/share/reloc/scenarios/paper-loose.textproto", sim)
        self.assertEqual(sim[sim.index("--change-ratio") + 1], "0.7")
        self.assertEqual(sim[sim.index("--seed") + 1], "3")
        for name in STAGES[1:6]:
            self.assertIn(f"{IMAGE_PREFIX}/share/reloc/scenarios/paper-loose.textproto",
                          config["services"][name]["command"], name)
        self.assertIn("/tmp/somewhere:/results",
                      [":".join(v.split(":")[:2]) if isinstance(v, str)
                       else f"{v['source']}:{v['target']}"
                       for v in config["services"]["evaluator"]["volumes"]])

    def test_the_runtime_stage_installs_the_libraries_the_executables_need(self):
        runtime = DOCKERFILE.read_text().split("AS runtime", 1)[1]
        listed = set(re.findall(r"\b(lib[\w.+-]+|fastdds-tools)\b", runtime))
        # What the listed packages pull in, and what every Debian image has.
        provided = set(listed) | {"libc6", "libgcc-s1", "libstdc++6", "zlib1g"}
        for package in listed:
            depends = subprocess.run(["apt-cache", "depends", "--important", package],
                                     capture_output=True, text=True).stdout
            provided |= set(re.findall(r"Depends: ([\w.+-]+)", depends))
        for name in STAGES:
            executable = BIN_DIR / self.config["services"][name]["command"][0]
            needed = re.findall(r"\(NEEDED\).*\[(.+)\]",
                                subprocess.run(["readelf", "-d", executable], capture_output=True,
                                               text=True).stdout)
            for library in needed:
                owner = ""
                for folder in ("/usr/lib/x86_64-linux-gnu", "/lib/x86_64-linux-gnu"):
                    owner = owner or subprocess.run(
                        ["dpkg", "-S", f"{folder}/{library}"], capture_output=True,
                        text=True).stdout.split(":")[0]
                self.assertNotEqual(owner, "", f"no package owns {library}")
                self.assertIn(owner, provided, f"{executable.name} needs {library} ({owner})")


@skip_unless(WHY_NOT_RUN)
class ComposeRunTest(PipelineTestCase):
    """The compose file's services, run as it states them, one network namespace each."""

    def setUp(self):
        super().setUp()
        self.config = compose_config(RELOC_RESULTS=str(self.tmp / "results"))
        self.lan = False  # the LAN override: each host's own address as RELOC_DDS_INTERFACE
        self.net = netns.TestNetwork(f"rc{DOMAIN}", ["discovery", *STAGES], f"10.232.{DOMAIN}")
        self.addCleanup(self.net.destroy)
        self.net.create()
        self.net.name_hosts()

    def environment(self, name):
        service = self.config["services"][name]
        env = {**os.environ, **{k: self.host_path(name, str(v))
                                for k, v in service.get("environment", {}).items()},
               "PATH": f"{BIN_DIR}:{os.environ['PATH']}"}
        env.pop("RELOC_DDS_INTERFACE", None)
        if self.lan:
            env["RELOC_DDS_INTERFACE"] = self.net.address(name)
        if "RELOC_HEALTH_FILE" in env:  # one per service: they share this machine's /tmp
            env["RELOC_HEALTH_FILE"] = str(self.tmp / f"{name}.health")
        return env

    def command(self, name):
        service = self.config["services"][name]
        argv = []
        for arg in service["command"]:
            arg = in_build(arg) if arg.startswith(IMAGE_PREFIX) else arg
            argv.append(self.host_path(name, arg))
        return argv

    def host_path(self, name, value):
        """A path in the service's container as this test gives it: a read-write volume's
        target is its source; a read-only volume's target (or a folder above one) is the copy
        under the service's own root (container_root); anything else is left as it is."""
        mounted = volumes(self.config["services"][name])
        for source, target, mode in mounted:
            if mode != "ro" and value == target:
                return source
        if value.startswith("/") and any(mode == "ro" and (target == value or target.startswith(
                value.rstrip("/") + "/")) for _, target, mode in mounted):
            return str(self.container_root(name) / value.lstrip("/"))
        return value

    def container_root(self, name):
        """The service's read-only volumes copied to their container paths under a folder of its
        own: the service reads these files and no other of their sources (no other identity's
        key, no CA key), as its container would."""
        root = self.tmp / f"root-{name}"
        if not root.exists():
            for source, target, mode in volumes(self.config["services"][name]):
                if mode == "ro":
                    copy = root / target.lstrip("/")
                    copy.parent.mkdir(parents=True, exist_ok=True)
                    if os.path.isdir(source):
                        shutil.copytree(source, copy)
                    else:
                        shutil.copy2(source, copy)
        return root

    def healthy(self, name):
        test = self.config["services"][name]["healthcheck"]["test"]
        self.assertEqual(test[0], "CMD-SHELL")
        script = test[1].replace("/tmp/reloc-health", str(self.tmp / f"{name}.health"))
        done = subprocess.run([*self.net.exec_prefix(name), "sh", "-c", script],
                              capture_output=True, timeout=10)
        return done.returncode == 0

    def start_service(self, name):
        return self.start_command([*self.net.exec_prefix(name), *self.command(name)], name,
                                  env=self.environment(name))

    def wait_healthy(self, name, process, timeout_s):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.healthy(name):
                return True
            if process.proc.poll() is not None:
                return False
            time.sleep(0.2)
        return False

    def test_the_services_run_as_stated_complete_the_pipeline(self):
        discovery = self.start_service("discovery")
        self.assertTrue(self.wait_healthy("discovery", discovery, 20), discovery.output())
        self.run_stages()

    def test_with_the_lan_override_they_complete_it_over_multicast_without_the_server(self):
        # One namespace per service stands for one host each (host networking, its address
        # as the interface); `up --no-deps`: no discovery service.
        self.config = compose_config(COMPOSE_LAN, RELOC_DDS_INTERFACE="192.0.2.7",
                                     RELOC_RESULTS=str(self.tmp / "results"))
        self.lan = True
        self.run_stages()
        self.assertGreater(self.net.sent_bytes("simulator"), 1_000_000)

    def test_with_the_secure_override_they_complete_it_each_with_its_own_identity(self):
        keystore = self.tmp / "keystore"
        done = subprocess.run([str(MAKE_KEYSTORE), str(keystore)], capture_output=True, text=True,
                              timeout=120)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        self.config = compose_config(COMPOSE_SECURE, RELOC_KEYSTORE=str(keystore),
                                     RELOC_RESULTS=str(self.tmp / "results"))
        # As Docker's DNS at `up`: the simulator starts when no other stage's container is up,
        # so their names do not resolve for it (it skips them); each other stage resolves it
        # and announces itself.
        (pathlib.Path("/etc/netns") / self.net.ns("simulator") / "hosts").write_text(
            f"127.0.0.1 localhost\n{self.net.address('simulator')} simulator\n"
            f"{self.net.address('discovery')} discovery\n")
        # `up` starts the discovery service too (the stages depend on it); nobody uses it.
        discovery = self.start_service("discovery")
        self.assertTrue(self.wait_healthy("discovery", discovery, 20), discovery.output())
        simulator = self.start_service("simulator")
        simulator.wait_for_line("DDS peer 'evaluator' does not resolve", 20)
        stages = self.run_stages(started={"simulator": simulator})
        for name, process in stages.items():
            # Secure, as its own identity, which had its own key and no other.
            identity = self.config["services"][name]["environment"]["RELOC_DDS_IDENTITY"]
            root = self.container_root(name)
            self.assertIn(f"DDS Security: identity '{identity}', keystore "
                          f"{root / KEYSTORE_MOUNT.lstrip('/')}", process.output(), name)
            keys = sorted(p.relative_to(root).as_posix() for p in root.rglob("*")
                          if p.is_file() and "key" in p.name)
            self.assertEqual(keys, [f"{KEYSTORE_MOUNT.lstrip('/')}/{identity}/key.pem"], name)

    def run_stages(self, started=None):
        """Starts the stages (but those `started` already) and checks the run; returns them."""
        (self.tmp / "results").mkdir()
        stages = {name: (started or {}).get(name) or self.start_service(name) for name in STAGES}
        for name in STAGES:
            # Healthy while running (the healthcheck's 10 s window, refreshed every second).
            self.assertTrue(self.wait_healthy(name, stages[name], 20),
                            f"{name} never healthy:\n{stages[name].output()}")
        evaluator = stages["evaluator"]
        self.assertEqual(evaluator.wait(240), 0, evaluator.output())
        for name in STAGES:
            self.assertEqual(stages[name].wait(30), 0, stages[name].output())
        ratio = self.config["services"]["simulator"]["command"]
        ratio = ratio[ratio.index("--change-ratio") + 1]
        self.assert_same_estimates(read_viewpoints(self.tmp / "results" / "viewpoints.csv"),
                                   self.in_process_estimates(ratio))
        self.assertTrue((self.tmp / "results" / "summary.json").exists())
        return stages


if __name__ == "__main__":
    unittest.main()
