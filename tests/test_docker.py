"""docker/: the image installs every package of the distribution, and the compose file runs real commands."""
import argparse
import re
import tomllib
from pathlib import Path

import yaml

from server.cli import parser

ROOT = Path(__file__).resolve().parents[1]


def test_the_image_copies_every_top_level_package():
    packages = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    copied = set(re.findall(r"^COPY (\S+) \1$", (ROOT / "docker" / "Dockerfile").read_text(), re.M))
    assert {p.split(".")[0] for p in packages} <= copied


def test_compose_commands_parse_with_the_cli():
    compose = yaml.safe_load((ROOT / "docker" / "compose.yaml").read_text())
    assert set(compose["services"]) == {"redis", "api", "worker"}
    for name in ("api", "worker"):
        command = compose["services"][name]["command"]
        assert command[0] == "droplab"
        args = parser().parse_args(command[1:])          # exits (fails the test) on an unknown flag
        assert isinstance(args, argparse.Namespace)
        assert args.queue == "redis://redis:6379/0"
        assert "data:/data" in compose["services"][name]["volumes"]
