"""Shared by the generators of the shipped measured tables (estimator/measured_*.cpp): the
command line recorded in each file, and the file's frame around the per-model tables."""
import shlex


def recorded_command(script, argv, tool, tool_flag):
    """The command as it is to be re-run: `script` and its arguments, without the tool path."""
    return script + " " + " ".join(shlex.quote(x) for x in argv
                                   if x != tool and not x.startswith(tool_flag))


def identifier(device):
    """kTwoLink for two-link: the C++ name of one model's table."""
    return "k" + "".join(p.capitalize() for p in device.replace("_", "-").split("-"))


def measured_models(specs, measure):
    """(device, C++ name, units, table) per DEVICE:FIRST-LAST spec, measured by
    `measure(device, first, last)` returning (units, table)."""
    for spec in specs:
        device, seeds = spec.split(":")
        first, last = (int(x) for x in seeds.split("-"))
        units, table = measure(device, first, last)
        yield device, identifier(device), units, table


def write_table(output, command, header, remeasure, bodies, model_type, function, names):
    """Writes the file: `bodies` are the per-model lines, `function` the lookup's signature
    returning `const model_type*` by device name and joint count over `names`."""
    lines = [
        "// clang-format off",
        "// Measured (generated; do not edit) with:",
        f"//   {command}",
        f"// Re-measure after any change to {remeasure}.",
        f'#include "{header}"',
        "",
        "namespace gravitas::estimator {",
        "namespace {",
        "",
    ]
    for body in bodies:
        lines += body + [""]
    lines += [
        "}  // namespace",
        "",
        f"{function} {{",
        f"  for (const {model_type}* m : {{{', '.join('&' + n for n in names)}}}) {{",
        "    if (m->device == device && m->joint_count == joint_count) return m;",
        "  }",
        "  return nullptr;",
        "}",
        "",
        "}  // namespace gravitas::estimator",
    ]
    with open(output, "w") as f:
        f.write("\n".join(lines) + "\n")
