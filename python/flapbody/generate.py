"""flapbody.generate: morphological parameters to a URDF (``flapbody generate``)."""
import json
import os

from . import _args
from . import _flapbody


def generate(morphology, out=None):
    """The URDF of a morphology (docs/MORPHOLOGY.md), checked to load as a model.

    morphology: a dict, or the path of a morphology JSON file. out: None to return the URDF
    text, or a file path to write it to (written only once the model has loaded; returns the
    path).
    """
    if isinstance(morphology, dict):
        try:
            text = json.dumps(morphology)
        except (TypeError, ValueError) as e:
            raise TypeError(f"morphology: not JSON-serializable ({e})") from None
        urdf = _flapbody.generate_urdf(text, "morphology dict")
    else:
        urdf = _flapbody.generate_urdf_file(_args.path("morphology", morphology))
    if out is None:
        return urdf
    if not isinstance(out, (str, os.PathLike)):
        raise TypeError(f"out={out!r}: expected a file path or None")
    out = os.fspath(out)
    folder = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(folder):
        raise FileNotFoundError(f"out={out!r}: no such folder {folder!r}")
    tmp = out + ".part"
    with open(tmp, "w") as f:
        f.write(urdf)
    os.replace(tmp, out)
    return out
