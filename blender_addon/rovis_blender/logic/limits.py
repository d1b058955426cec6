"""The limits of what the add-on takes, checked before anything in Blender changes: a NaN, an
infinity or a typo is a ValueError naming the argument and its range, never a crash in the core
(fps=1e19 used to take Blender down) or a half-written animation. The core's own ranges
(cpp_core/include/rovis/core/limits.hpp) and Blender's frame limits. bpy-free."""
import math
import numbers

FPS = (1.0, 1000.0)               # frames a second, as the core samples or keys them
TOLERANCE = (1e-6, 1.0)           # key fitting: a weight is a float, below 1e-6 nothing changes
RATE = (0.1, 10.0)                # the speech rate factor (1 is Romanian's own pace)
SYLLABLES_PER_SECOND = (0.0, 30.0)  # 0: the rate factor decides
EMOTION_INTENSITY = (0.0, 1.0)    # scales the tags' own intensities; 0 turns emotions off
SEED = (0, 2**64 - 1)             # the core's blink seed is a 64-bit unsigned number
FRAME = (-1048574.0, 1048574.0)   # Blender's MINAFRAME and MAXFRAME
MODELS = ("paper", "cohen-massaro")
ON_MISSING = ("error", "skip")


def _show(x):
    """A limit for a message: 1,048,574 rather than 1.04857e+06; 1e-06 as it is."""
    return f"{int(x):,}" if float(x).is_integer() else f"{x:g}"


def number(value, name, lowest, highest):
    """`value` as a float if it is a finite real number within [lowest, highest]; else a
    ValueError naming `name` and the range."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        value = float(value)
        if math.isfinite(value) and lowest <= value <= highest:
            return value
    raise ValueError(f"{name} must be a number from {_show(lowest)} to {_show(highest)}, not {value!r}")


def whole(value, name, lowest, highest):
    """`value` as an int if it is a whole number within [lowest, highest]; else a ValueError."""
    if isinstance(value, numbers.Integral) and not isinstance(value, bool) and lowest <= value <= highest:
        return int(value)
    raise ValueError(f"{name} must be a whole number from {_show(lowest)} to {_show(highest)}, not {value!r}")


def choice(value, name, allowed):
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(allowed)}, not {value!r}")
    return value


def check_speech(*, rate, syllables_per_second, model, emotion_intensity, blinks, seed, on_missing):
    """The core's animation settings and Generate's on_missing, checked (ValueError if not)."""
    number(rate, "rate", *RATE)
    number(syllables_per_second, "syllables_per_second", *SYLLABLES_PER_SECOND)
    choice(model, "model", MODELS)
    number(emotion_intensity, "emotion_intensity", *EMOTION_INTENSITY)
    if not isinstance(blinks, (bool, int)):
        raise ValueError(f"blinks must be True or False, not {blinks!r}")
    whole(seed, "seed", *SEED)
    choice(on_missing, "on_missing", ON_MISSING)


def check_end_frame(frame_end):
    """An animation must end within Blender's frames (it also bounds the keys to write)."""
    if not frame_end <= FRAME[1]:
        raise ValueError(f"the animation would end on frame {frame_end:,.0f}, past Blender's last frame "
                         f"{_show(FRAME[1])}: start earlier, lower the fps or shorten the text")
