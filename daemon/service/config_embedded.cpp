// The embedded default configuration: what gravitasd runs without --config (and without
// /etc/gravitas/gravitasd.toml), with a comment on every key. The package installs this text as
// the conffile.
#include <string_view>

#include "daemon/service/config.hpp"

namespace gravitas::daemon::service {

namespace {

constexpr std::string_view kEmbedded =
    R"toml(# gravitasd configuration. Every key is optional. Without --config, gravitasd reads
# /etc/gravitas/gravitasd.toml when it exists (the package installs it with this text), else it
# uses this text, which is embedded in it. Flags override the file.

[daemon]
# What a cycle runs: "estimator" calibrates the simulated device with the estimator;
# "synthetic" produces a deterministic, seeded result after `synthetic.cycle_time` (for tests
# of the service itself: signals, storage, DDS; never for health decisions). --runner.
runner = "estimator"
# Accept fault injection (inject_fault, clear_faults) on the DDS command topic. Tests and the
# harness only; same as --test-mode.
test_mode = false
# Stop after this many cycles of every device and exit 0 (0: run until stopped). --cycles.
cycles = 0
# Cycles that run at once, each on its own thread (0: one per core the machine has).
workers = 0
# Pacing of the 1 kHz loop of every device that does not set its own `pace` (a [[device]]'s
# `pace` wins over this and over --pace, which sets this). "none": as fast as the CPU allows
# (simulated devices). "realtime": one period of wall time per sample against absolute
# deadlines, on a SCHED_FIFO thread with memory locked where permitted (docs/REALTIME.md; a
# warning says what is missing where not, and pacing goes on at normal priority).
pace = "none"
# SCHED_FIFO priority of a paced loop's thread, 1..99.
pace_priority = 80
# A paced cycle that missed more than this fraction of its deadlines (woke over 200 us late,
# or its work overran the period) is abandoned: logged as an error with its figures, the
# device's health says so, nothing of it is stored or diagnosed. 0..1.
pace_max_miss_fraction = 0.01

[schedule]
# Time between the starts of two full calibrations of a device: "0" (back to back), "500ms",
# "30s", "5m", "10min", "1h 30min" (a number needs a unit). --interval. `calibration_interval`
# is the same setting under its other name (give one). A real device: "24h".
interval = "10s"
# Time between the starts of two cycles of a device between its full calibrations, each a quick
# check of the last one ("0": no checks, every cycle calibrates). A check that fails schedules a
# full calibration at once. Shorter than the calibration interval. A real device: "10min".
check_interval = "0"
# Full calibrations the schedule (or a failed check) asks for run only inside this daily window,
# "HH:MM-HH:MM" in local time (it may pass midnight); quick checks and a calibrate command run
# at any time. Left out: any time. A real device in service: e.g. window = "02:00-04:00".
# Each next start is moved by up to this fraction of the interval, seeded per device and
# cycle, so that a fleet does not calibrate in lock-step. 0..0.5.
jitter = 0.1
# A cycle still running after this long is abandoned and reported; the other devices go on
# ("0": no limit).
cycle_timeout = "10m"

# One [[device]] table per supervised hand-controller. --device replaces the list.
[[device]]
id = "hand-1"       # unique in this daemon: the DDS key and the store's device id
model = "two-link"  # embedded model ("two-link", "six-dof") or a device TOML file
seed = 1            # simulator seed of this instance
method = "default"  # calibration method: "default" or "paper"
# pace = "realtime" # this device's pacing, "none" or "realtime" (default: daemon.pace)
# A device behind a driver plugin (docs/DRIVERS.md) instead of the built-in simulator:
# driver = "/usr/lib/x86_64-linux-gnu/gravitas/libgravitas-simulator.so"  # the plugin's path
# driver_config = "model=two-link; seed=7"  # handed to the driver's open() as written
# description = "/etc/gravitas/hand.toml"   # device file, if the driver does not describe it
# With a driver, model names the model whose signatures diagnostics use.

[thresholds]
# Limits on each converged cycle's own figures (WARN past one), applied by diagnostics beside drift.
# WARN when the peak |current| / limit of the cycle exceeds this. 1.0 (the default) never warns:
# the estimator's own self-test already fails a joint whose motors saturate for long.
max_current_fraction_warn = 1.0
gain_ci95_halfwidth_warn_percent = 0.5  # 95 % interval half-width of the gain, % of the gain
offset_ci95_halfwidth_warn_deg = 0.75   # 95 % interval half-width of the offset, degrees
# A device whose last completed cycle is older than this many intervals is STALE.
stale_after_intervals = 3

[storage]
# SQLite history. Empty: $GRAVITAS_DB, else $STATE_DIRECTORY/history.db (systemd), else
# /var/lib/gravitas/history.db. --db.
path = ""
# Retention, enforced by a background thread of gravitasd on its own connection in short
# transactions (a cycle's store waits at most one batch): a pass at start, then every
# `retention_interval` ("0": never). Ages in days, fractions allowed; 0 keeps forever. Deleting a
# cycle deletes its results and trace; fault events are always kept.
retention_interval = "1h"
trace_max_age_days = 90     # parameter traces, the bulk of the file
verdict_max_age_days = 0    # health verdicts
cycle_max_age_days = 0      # whole cycles

[dds]
# DDS domain id, 0..232. --domain. When neither sets it: $ROS_DOMAIN_ID, else 0.
# domain = 0
localhost_only = true  # UDPv4 on 127.0.0.1 only, unicast discovery, no multicast
interfaces = []        # with localhost_only = false: IPv4 addresses to use (empty: all)
peers = []             # extra unicast discovery peers (IPv4 addresses)
liveliness_lease = "3s"  # 300ms..3s: readers declare the daemon dead after this long silent
# rt/diagnostics (ROS 2 /diagnostics) is republished this often from the latest verdicts, and at
# once when a level changes ("0": only when health is published).
diagnostics_period = "1s"
# Fast DDS Discovery Servers ("IPv4:port"; the n-th entry is server id n, as in
# ROS_DISCOVERY_SERVER): when set, the daemon discovers through them instead of multicast or
# its unicast peers. E.g. ["127.0.0.1:11811"] for `fast-discovery-server -i 0`.
discovery_servers = []

# DDS Security (docs/DAEMON.md, "Authenticated DDS"): with this table every participant must
# prove an identity signed by identity_ca, reads and writes only the topics its signed
# permissions grant, and all traffic is encrypted; commands then need the permission to publish
# on gravitas/command/request. Six absolute paths, all required:
# [dds.security]
# identity_ca = "/etc/gravitas/dds/identity_ca.pem"
# certificate = "/etc/gravitas/dds/cert.pem"
# private_key = "/etc/gravitas/dds/key.pem"
# permissions_ca = "/etc/gravitas/dds/permissions_ca.pem"
# governance = "/etc/gravitas/dds/governance.p7s"
# permissions = "/etc/gravitas/dds/permissions.p7s"

[commands]
# When not empty, every DDS command must carry this token. Without a token and without
# [dds.security] only get_state is answered (--test-mode accepts every command).
token = ""

[synthetic]
cycle_time = "200ms"  # wall time a synthetic cycle takes (it can be interrupted)
)toml";

}  // namespace

std::string_view embedded_config() { return kEmbedded; }

}  // namespace gravitas::daemon::service
