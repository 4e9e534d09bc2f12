"""The shipped scene files by name, wherever their group folder under scenes/ puts them (scenes/scene_catalogue.hpp
is the C++ side). Imported by the plotting and benchmark scripts: `from shipped_scenes import scene_path`."""
import glob
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def scene_path(name):
    """The shipped scene file of a name, in whichever group folder of scenes/ holds it."""
    found = glob.glob(os.path.join(ROOT, "scenes", "*", name + ".toml"))
    if len(found) != 1:
        sys.exit("no single shipped scene named %r under %s" % (name, os.path.join(ROOT, "scenes")))
    return found[0]
