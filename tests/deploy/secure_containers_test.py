#!/usr/bin/env python3
"""The secure profile in the containers (issue 21), as far as it can be tested without a
container engine: deploy/compose.secure.yaml gives each role read-only exactly its own
identity plus the CA certificate and the signed documents (never the CA key, never another
role's key), and deploy/entrypoint.sh, run here by sh with stand-in programs on PATH,
starts a role with its identity and refuses, naming the file, when the material is
missing, unreadable or holds the CA key. When `docker compose` or `docker-compose` is
installed, the merged compose configuration is also checked (and that compose refuses
to start without QUADMPC_SECURE_DIR); else that part is said to be skipped.

  secure_containers_test.py
"""
import os
import shutil
import stat
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEPLOY = os.path.join(ROOT, "deploy")
MOUNT = "/run/quadmpc/secure"
ROLES = ("sim", "service", "mission", "teleop", "bridge")
SHARED = ("ca_cert.pem", "governance.p7s", "permissions.p7s")
SECURE_EXIT = 78
PROGRAMS = {"sim": "quadmpc-sim", "service": "quadmpc-service", "mission": "quadmpc-mission",
            "teleop": "quadmpc-teleop", "bridge": "quadmpc-bridge"}

failures = []


def check(ok, text):
    print(("ok   " if ok else "FAIL ") + text, flush=True)
    if not ok:
        failures.append(text)


def role_files(role):
    return set(SHARED) | {f"{role}_cert.pem", f"{role}_key.pem"}


def check_overlay():
    base = yaml.safe_load(open(os.path.join(DEPLOY, "compose.yaml")))["services"]
    overlay = yaml.safe_load(open(os.path.join(DEPLOY, "compose.secure.yaml")))["services"]
    check(set(overlay) == set(ROLES) and set(ROLES) <= set(base),
          f"compose.secure.yaml covers the roles {sorted(overlay)} of compose.yaml's services")
    for role, service in overlay.items():
        env = service.get("environment") or {}
        check(env.get("QUADMPC_PROFILE") == "secure" and env.get("QUADMPC_ROLE") == role
              and env.get("QUADMPC_SECURE_DIR") == MOUNT,
              f"{role}: profile secure, role {env.get('QUADMPC_ROLE')}, material at {env.get('QUADMPC_SECURE_DIR')}")
        mounted = {}
        for volume in service.get("volumes") or []:
            source, target, mode = volume.rsplit(":", 2)
            mounted[os.path.basename(target)] = (source, target, mode)
        check(set(mounted) == role_files(role),
              f"{role}: mounts exactly its {len(role_files(role))} files (got {sorted(mounted)})")
        check(all(m == "ro" and t == f"{MOUNT}/{name}" and s.startswith("${QUADMPC_SECURE_DIR:?")
                  and s.endswith("}/" + name) for name, (s, t, m) in mounted.items()),
              f"{role}: each read-only, from $QUADMPC_SECURE_DIR (required), to {MOUNT}")
        check(str(service.get("user", "")).startswith("${QUADMPC_UID"),
              f"{role}: runs as QUADMPC_UID:QUADMPC_GID ({service.get('user')})")


def compose_command():
    if shutil.which("docker") and subprocess.run(["docker", "compose", "version"], capture_output=True).returncode == 0:
        return ["docker", "compose"]
    if shutil.which("docker-compose"):
        return ["docker-compose"]
    return None


def check_compose_config(keys):
    compose = compose_command()
    if compose is None:
        print("skip compose config: neither `docker compose` nor docker-compose is installed here")
        return
    files = ["-f", os.path.join(DEPLOY, "compose.yaml"), "-f", os.path.join(DEPLOY, "compose.secure.yaml")]
    env = {k: v for k, v in os.environ.items() if k != "QUADMPC_SECURE_DIR"}
    missing = subprocess.run(compose + files + ["config"], capture_output=True, text=True, env=env)
    check(missing.returncode != 0 and "QUADMPC_SECURE_DIR" in missing.stderr,
          f"compose refuses to start without QUADMPC_SECURE_DIR: {missing.stderr.strip()[:200]}")
    ok = subprocess.run(compose + files + ["config"], capture_output=True, text=True,
                        env=dict(env, QUADMPC_SECURE_DIR=keys))
    merged = yaml.safe_load(ok.stdout) if ok.returncode == 0 else {}
    services = merged.get("services") or {}
    check(ok.returncode == 0 and set(ROLES) <= set(services), f"merged configuration parses {ok.stderr.strip()[:200]}")
    for role in ROLES:
        service = services.get(role) or {}
        env = service.get("environment") or {}
        sources = sorted(os.path.basename(v["source"] if isinstance(v, dict) else v.split(":")[0])
                         for v in service.get("volumes") or [] if "/run/quadmpc/secure" in str(v))
        check(env.get("QUADMPC_PROFILE") == "secure" and env.get("QUADMPC_ROLE") == role
              and env.get("QUADMPC_DOMAIN") is not None and set(sources) == role_files(role),
              f"merged {role}: profile {env.get('QUADMPC_PROFILE')}, role {env.get('QUADMPC_ROLE')}, "
              f"domain {env.get('QUADMPC_DOMAIN')} (from compose.yaml), secure mounts {sources}")


def make_stubs(tmp):
    """Stand-ins for the image's programs: each prints its role, material and arguments."""
    stubs = os.path.join(tmp, "bin")
    os.makedirs(stubs)
    for name in list(PROGRAMS.values()) + ["quadmpc-c-client"]:
        path = os.path.join(stubs, name)
        with open(path, "w") as f:
            f.write("#!/bin/sh\n[ \"${1:-}\" = --print-sim-args ] && exit 0\n"
                    "echo \"stub $(basename \"$0\") profile=${QUADMPC_PROFILE:-} role=${QUADMPC_ROLE:-} "
                    "dir=${QUADMPC_SECURE_DIR:-}\"\n")
        os.chmod(path, 0o755)
    return stubs


def mount_of(keys, tmp, role, name, extra=(), drop=()):
    """A directory as compose.secure.yaml would mount it for `role`."""
    mount = os.path.join(tmp, name)
    os.makedirs(mount)
    for f in (role_files(role) | set(extra)) - set(drop):
        shutil.copy(os.path.join(keys, f), os.path.join(mount, f))
    os.chmod(mount, 0o755)
    return mount


def entrypoint(stubs, args, secure_dir=None, profile="secure", user=None, tmp="/tmp"):
    env = {"PATH": stubs + ":/usr/bin:/bin", "QUADMPC_HOME": tmp, "QUADMPC_PROFILE": profile}
    if secure_dir:
        env["QUADMPC_SECURE_DIR"] = secure_dir
    argv = ["sh", os.path.join(DEPLOY, "entrypoint.sh")] + args
    if user is not None:
        argv = ["setpriv", f"--reuid={user}", f"--regid={user}", "--clear-groups"] + argv
    run = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=30)
    return run.returncode, run.stdout + run.stderr


def check_entrypoint(keys, tmp):
    stubs = make_stubs(tmp)
    code, out = entrypoint(stubs, ["sim"], profile="loopback", tmp=tmp)
    check(code == 0 and "role= " in out, f"loopback: the sim starts, no identity needed ({out.strip()})")
    for role in ROLES:
        mount = mount_of(keys, tmp, role, f"mount_{role}")
        code, out = entrypoint(stubs, [role] + (["demo"] if role == "mission" else []), mount, tmp=tmp)
        check(code == 0 and f"stub {PROGRAMS[role]} profile=secure role={role} dir={mount}" in out,
              f"secure: {role} starts with its own identity ({out.strip().splitlines()[-1]})")
    code, out = entrypoint(stubs, ["sim"], os.path.join(tmp, "nowhere"), tmp=tmp)
    check(code == SECURE_EXIT and "nowhere does not exist in the container" in out
          and "compose.secure.yaml" in out, f"secure, no material: exit {code}, says so")
    mount = mount_of(keys, tmp, "sim", "mount_no_key", drop=("sim_key.pem",))
    code, out = entrypoint(stubs, ["sim"], mount, tmp=tmp)
    check(code == SECURE_EXIT and f"{mount}/sim_key.pem, which is missing" in out,
          f"secure, sim_key.pem missing: exit {code}, named")
    mount = mount_of(keys, tmp, "service", "mount_ca_key", extra=("ca_key.pem",))
    code, out = entrypoint(stubs, ["service"], mount, tmp=tmp)
    check(code == SECURE_EXIT and "ca_key.pem (the CA's private key) is in the container" in out,
          f"secure, the CA key mounted: exit {code}, refused")
    mount = mount_of(keys, tmp, "mission", "mount_wrong_role")
    code, out = entrypoint(stubs, ["teleop"], mount, tmp=tmp)
    check(code == SECURE_EXIT and "teleop_cert.pem, which is missing" in out,
          f"secure, another role's material: exit {code}, the teleop's certificate named")
    check_unreadable(keys, tmp, stubs)
    code, out = entrypoint(stubs, ["health"], mount, tmp=tmp)
    check(code == SECURE_EXIT and "Cyclone DDS C client" in out, f"secure, health: exit {code}, says why")


def check_unreadable(keys, tmp, stubs):
    """The key readable by its owner only, the container as another user."""
    mount = mount_of(keys, tmp, "sim", "mount_unreadable")
    os.chmod(os.path.join(mount, "sim_key.pem"), stat.S_IRUSR | stat.S_IWUSR)
    os.chmod(tmp, 0o755)
    if os.geteuid() == 0 and shutil.which("setpriv"):
        user = 65534  # nobody: as the image's uid 10001 is, not the files' owner
    elif os.geteuid() != 0:
        os.chmod(os.path.join(mount, "sim_key.pem"), 0)
        user = None
    else:
        print("skip unreadable key: root without setpriv cannot run as another user")
        return
    code, out = entrypoint(stubs, ["sim"], mount, user=user, tmp=tmp)
    check(code == SECURE_EXIT and "cannot read" in out and "QUADMPC_UID" in out,
          f"secure, key unreadable by the container's user: exit {code}, says how to fix")


def main():
    tmp = tempfile.mkdtemp(prefix="quadmpc-secure-containers-")
    try:
        keys = os.path.join(tmp, "keys")
        init = subprocess.run([os.path.join(DEPLOY, "secure-init.sh"), keys], capture_output=True, text=True,
                              timeout=120)
        check(init.returncode == 0, f"secure init: {init.stderr.strip().splitlines()[-1] if init.stderr else ''}")
        if init.returncode != 0:
            return 1
        check_overlay()
        check_compose_config(keys)
        check_entrypoint(keys, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{len(failures)} check(s) failed" if failures else "PASS")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
