"""What the timing scripts (default_job.py, perf_record.py) share: the machine description
recorded with every measurement, the built tools they run, and bare mj_step physics."""
import json
import os
import subprocess
import sys


def machine():
    """CPU model, logical cores, OS and the load when the measurement started."""
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {"cpu": cpu, "logical_cores": os.cpu_count(), "os": " ".join(os.uname()[i] for i in (0, 2, 4)),
            "load_before": os.getloadavg()[0]}


def built_tools(build):
    """(safe-rl-bench, srl_raw_physics) of the build folder; exits with a message if missing."""
    tools = (os.path.join(build, "framework", "safe-rl-bench"), os.path.join(build, "benchmarks", "srl_raw_physics"))
    for tool in tools:
        if not os.access(tool, os.X_OK):
            sys.exit(f"error: {tool} is missing; build first (scripts/build.sh)")
    return tools


def raw_physics(tool, robot, env_steps):
    """srl_raw_physics's JSON record for `env_steps` environment steps of `robot`."""
    return json.loads(subprocess.run([tool, robot, str(env_steps)], check=True, capture_output=True,
                                     text=True).stdout)


def write_json(path, record):
    """Writes `record` as indented JSON, creating the folder."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w") as f:
        json.dump(record, f, indent=2)
        f.write("\n")
