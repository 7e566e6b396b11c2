//! The command line, declared with clap's derive, and each subcommand's flags turned into its
//! typed request ([`crate::commands`]): `SimulateArgs::request` gives a `SimulateRequest`, and
//! so on. Values are parsed and range-checked here (see [`crate::values`]), so every malformed
//! number or name is a one-line usage error before anything runs; names of systems and
//! parameters are checked against the list of systems by the commands.

use crate::commands::demo::DemoRequest;
use crate::commands::equations::EquationsRequest;
use crate::commands::export::{ExportRequest, ExportSource, Language};
use crate::commands::g2::{BeamRequest, G2Outputs, G2Request, RingRequest};
use crate::commands::list::ListRequest;
use crate::commands::merge::MergeRequest;
use crate::commands::section::{SectionOutputs, SectionRequest};
use crate::commands::sensitivity::SensitivityRequest;
use crate::commands::simulate::{SimulateOutputs, SimulateRequest, SystemChoice};
use crate::commands::stability::StabilityRequest;
use crate::errors::CliError;
use crate::interface::{Crossing, EquationFormat};
use crate::output::bar;
use crate::values::{self, EquilibriumSpec, SweepSpec};
use clap::{Args, Parser, Subcommand};
use ep_core::Method;
use std::io::IsTerminal;
use std::path::PathBuf;

const ABOUT: &str = "Euler-Poincaré mechanics from declared Lagrangians: simulate, show the derived equations, analyse stability, plot.";

const AFTER_HELP: &str = "\
Without a subcommand, ep runs the demonstration (the heavy top with every method).

Examples:
  ep list
  ep equations heavy-top --latex
  ep simulate lagrange-top --set i3=0.6 --t-end 30 --plot top.svg --out top.csv
  ep simulate free-rigid-body --method implicit-midpoint --dt 0.1 --json
  ep stability free-rigid-body --equilibrium axis=2,spin=1
  ep section heavy-top --plane g3=0 --direction rising --count 2000 --axes g1,p3 --plot section.svg --out section.csv
  ep sensitivity heavy-top --method gauss6 --dt 0.01 --t-end 5
  ep stability lagrange-top --set i1=1 --set i3=0.5 --set m=1 --set g=1 --set l=1 --sweep spin=0..10
  ep export heavy-top --lang c --out gen

Exit status: 0 success, 2 bad input (one line on stderr), 1 a run that failed numerically.";

/// `ep`: see `ep --help`.
#[derive(Debug, Parser)]
#[command(name = "ep", version, about = ABOUT, after_help = AFTER_HELP)]
pub struct Cli {
    /// Print only results: no progress bar, no notes on stderr.
    #[arg(short, long, global = true)]
    pub quiet: bool,

    /// What to do (default: the demonstration).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The demonstration: the heavy top with every method, a summary table and a picture.
    Demo(DemoArgs),
    /// Every system with its algebra, state, parameters (with defaults) and equilibria.
    List(ListArgs),
    /// The Euler-Poincaré equations derived for a system.
    Equations(EquationsArgs),
    /// Integrate a system; print a summary, write the trajectory and a picture.
    Simulate(SimulateArgs),
    /// Eigenvalues of the linearization at an equilibrium, or where a family loses stability.
    Stability(StabilityArgs),
    /// dx(T)/dx0 and dx(T)/dp of one run, as JSON (exact generated Jacobians).
    Sensitivity(SensitivityArgs),
    /// The anomalous spin precession of a charged particle in a uniform magnetic field (g-2).
    G2(G2Args),
    /// A Poincaré section: many orbits on one energy surface, their crossings of a plane.
    Section(SectionArgs),
    /// Merge the partial results of `ep g2 --ring --beam N --shard I/N` into the full beam's.
    Merge(MergeArgs),
    /// Write a system's equations as C source (plain C99, or CasADi's external functions).
    Export(ExportArgs),
}

/// `ep export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The system (see `ep list`); or give `--declaration FILE.ep` instead.
    #[arg(
        required_unless_present = "declaration",
        conflicts_with = "declaration"
    )]
    pub system: Option<String>,
    /// A system declared in a file instead of a built-in (as for `ep simulate`; its `param`
    /// and `state` lines are not needed: the C takes the parameters as an argument).
    #[arg(long, value_name = "FILE")]
    pub declaration: Option<PathBuf>,
    /// `c`: plain C99 functions; `casadi`: CasADi's external-function interface
    /// (`casadi.external("NAME_rhs", "NAME.so")`, with its exact Jacobian).
    #[arg(long, value_name = "LANG", value_parser = language)]
    pub lang: Language,
    /// The directory for NAME.h and NAME.c (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

fn language(s: &str) -> Result<Language, String> {
    match s.to_ascii_lowercase().as_str() {
        "c" => Ok(Language::C),
        "casadi" => Ok(Language::Casadi),
        _ => Err(format!("`{s}` is not an export language: c or casadi")),
    }
}

impl ExportArgs {
    /// The request.
    pub fn request(&self) -> ExportRequest {
        let source = match (&self.declaration, &self.system) {
            (Some(path), _) => ExportSource::Declaration(path.clone()),
            (None, system) => ExportSource::System(system.clone().unwrap_or_default()),
        };
        ExportRequest {
            source,
            language: self.lang,
            out: self.out.clone(),
        }
    }
}

/// `ep merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The partial-result files (JSON), one per shard, in any order.
    #[arg(value_name = "PARTS", required = true)]
    pub parts: Vec<PathBuf>,
}

/// `ep g2`.
#[derive(Debug, Args)]
pub struct G2Args {
    /// The particle: muon or electron (constants in `ep_systems::relativistic::constants`).
    #[arg(long, default_value = "muon")]
    pub particle: String,
    /// Override the rest energy, in MeV.
    #[arg(long, value_name = "M", value_parser = values::number, allow_hyphen_values = true)]
    pub mass_mev: Option<f64>,
    /// Override the charge, in units of the elementary charge.
    #[arg(long, value_name = "Q", value_parser = values::number, allow_hyphen_values = true)]
    pub charge: Option<f64>,
    /// Override the anomaly a = (g - 2) / 2.
    #[arg(long, value_name = "A", value_parser = values::number, allow_hyphen_values = true)]
    pub anomaly: Option<f64>,
    /// The magnetic field, in tesla (required without --ring; with --ring 1.4513 by default).
    #[arg(long, value_name = "B_TESLA", value_parser = values::number, allow_hyphen_values = true)]
    pub field: Option<f64>,
    /// The Lorentz factor.
    #[arg(long, value_name = "G", conflicts_with = "magic", value_parser = values::number, allow_hyphen_values = true)]
    pub gamma: Option<f64>,
    /// Use the magic Lorentz factor sqrt(1 + 1/a).
    #[arg(long)]
    pub magic: bool,
    /// Which equations move the spin: bmt, seed (corrected), reduced (full reduction).
    #[arg(long, default_value = "bmt")]
    pub model: String,
    /// Cyclotron turns to integrate.
    #[arg(long, value_name = "N", default_value_t = 10.0, value_parser = values::number, allow_hyphen_values = true)]
    pub periods: f64,
    /// One JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// The storage ring: uniform vertical B0 and a continuous electrostatic quadrupole.
    #[command(flatten)]
    pub ring: RingArgs,
}

/// The `--ring` options of `ep g2`.
#[derive(Debug, Args)]
pub struct RingArgs {
    /// Track in the storage ring (needs --magic).
    #[arg(long)]
    pub ring: bool,
    /// The field index n of the quadrupole.
    #[arg(
        long = "n",
        value_name = "N",
        default_value_t = 0.108,
        requires = "ring"
    )]
    pub field_index: f64,
    /// The nominal radius R0 in metres (B0 then follows from the magic momentum).
    #[arg(long, value_name = "R0", requires = "ring", conflicts_with = "field")]
    pub radius: Option<f64>,
    /// Vertical betatron amplitude, metres.
    #[arg(
        long,
        value_name = "A_METRES",
        default_value_t = 0.0,
        requires = "ring"
    )]
    pub vertical_amplitude: f64,
    /// Radial betatron amplitude about the closed orbit, metres.
    #[arg(
        long,
        value_name = "A_METRES",
        default_value_t = 0.0,
        requires = "ring"
    )]
    pub radial_amplitude: f64,
    /// Momentum offset dp/p (the particle starts on its closed orbit).
    #[arg(long, value_name = "DELTA", default_value_t = 0.0, requires = "ring")]
    pub momentum_offset: f64,
    /// Turns tracked (the f_a window).
    #[arg(long, value_name = "K", default_value_t = 200, requires = "ring")]
    pub turns: usize,
    /// Quadrupole stations: K stations, station k covering the azimuth [2 pi k/K, 2 pi k/K +
    /// 2 pi F/K) with field index n/F (1 with coverage 1: the continuous quadrupole).
    #[arg(long, value_name = "K", default_value_t = 1, requires = "ring")]
    pub quads: usize,
    /// The fraction F of the circumference the stations cover (the Fermilab ring: --quads 4
    /// --quad-coverage 0.43).
    #[arg(long, value_name = "F", default_value_t = 1.0, requires = "ring")]
    pub quad_coverage: f64,
    /// Aperture: a circle of radius R metres about the nominal orbit; a particle that leaves
    /// it is lost there and excluded from f_a.
    #[arg(long, value_name = "R", requires = "ring")]
    pub aperture: Option<f64>,
    /// Electric dipole moment eta (d = eta e hbar / (4 m c)): tilts the precession plane.
    #[arg(long, value_name = "ETA", default_value_t = 0.0, requires = "ring")]
    pub edm: f64,
    /// Track a sampled beam of N particles instead of one.
    #[arg(long, value_name = "N", requires = "ring")]
    pub beam: Option<u64>,
    /// Track one particle per value of a quantity and print the measured shift beside the
    /// estimate: vertical-amplitude=A1,A2,.. (metres), radial-amplitude=.., momentum-offset=..,
    /// quad-coverage=F1,F2,.., edm=ETA1,ETA2,..
    #[arg(
        long,
        value_name = "QUANTITY=V1,V2,..",
        requires = "ring",
        conflicts_with = "beam"
    )]
    pub scan: Option<String>,
    /// With --scan: draw the measured shift and the estimate against the quantity (SVG).
    #[arg(long, value_name = "FILE", requires = "scan")]
    pub plot: Option<PathBuf>,
    /// RMS momentum offset of the beam.
    #[arg(long, value_name = "S", default_value_t = 0.0, requires = "beam")]
    pub sigma_delta: f64,
    /// RMS height of the beam, metres.
    #[arg(long, value_name = "S", default_value_t = 0.0, requires = "beam")]
    pub sigma_y: f64,
    /// RMS radial betatron offset of the beam from its closed orbits, metres.
    #[arg(long, value_name = "S", default_value_t = 0.0, requires = "beam")]
    pub sigma_x: f64,
    /// Sampling seed.
    #[arg(long, value_name = "K", default_value_t = 1, requires = "beam")]
    pub seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "T", requires = "beam")]
    pub threads: Option<usize>,
    /// Run only shard I of N and print its partial result (for `ep merge`).
    #[arg(long, value_name = "I/N", requires = "beam")]
    pub shard: Option<String>,
    /// Keep the beam's progress in FILE (written atomically every few seconds, and on SIGTERM
    /// or SIGINT, which then end the run with exit status 3).
    #[arg(long, value_name = "FILE", requires = "beam")]
    pub checkpoint: Option<PathBuf>,
    /// Continue the beam from the checkpoint FILE (of the same flags and seed) instead of
    /// starting over.
    #[arg(long, value_name = "FILE", requires = "beam")]
    pub resume: Option<PathBuf>,
}

/// `ep demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Directory for the picture (created if missing).
    #[arg(long, value_name = "DIR", default_value = "ep-out")]
    pub out_dir: PathBuf,
    /// End time of every run (each method's picture and row stop there).
    #[arg(long, value_name = "T", value_parser = values::positive, allow_hyphen_values = true, default_value_t = crate::commands::demo::T_END)]
    pub t_end: f64,
}

/// `ep list`.
#[derive(Debug, Args)]
pub struct ListArgs {
    /// One JSON object on stdout instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `ep equations`.
#[derive(Debug, Args)]
pub struct EquationsArgs {
    /// The system (see `ep list`).
    pub system: String,
    /// LaTeX instead of Unicode.
    #[arg(long)]
    pub latex: bool,
}

/// A state given on the command line, `V1,V2,...`.
#[derive(Debug, Clone, PartialEq)]
pub struct StateValues(pub Vec<f64>);

fn state_values(s: &str) -> Result<StateValues, String> {
    values::state(s).map(StateValues)
}

/// `ep simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The system (see `ep list`); or give `--declaration FILE.ep` instead.
    #[arg(required_unless_present = "declaration")]
    pub system: Option<String>,

    /// A system declared in a file instead of a built-in: the attribute text of
    /// `#[euler_poincare(...)]`, with optional `param NAME = VALUE` and `state = [..]` lines.
    #[arg(long, value_name = "FILE.ep", conflicts_with = "system")]
    pub declaration: Option<PathBuf>,

    /// Set a parameter of the system (repeatable), e.g. --set i1=2.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = values::assignment, allow_hyphen_values = true)]
    pub set: Vec<(String, f64)>,

    /// Initial state, comma separated, momenta then advected quantities (the order of `ep list`).
    #[arg(long, value_name = "V1,V2,...", value_parser = state_values, allow_hyphen_values = true)]
    pub state: Option<StateValues>,

    /// Method: rk4, dopri5 or dop853 (adaptive), implicit-midpoint, gauss4, gauss6 [default: per
    /// system].
    #[arg(long, value_name = "M", value_parser = values::method)]
    pub method: Option<Method>,

    /// Step size (the first step for dopri5 and dop853) [default: per system].
    #[arg(long, value_name = "H", value_parser = values::positive, allow_hyphen_values = true)]
    pub dt: Option<f64>,

    /// End time, from t = 0 [default: per system].
    #[arg(long, value_name = "T", value_parser = values::non_negative, allow_hyphen_values = true)]
    pub t_end: Option<f64>,

    /// Relative tolerance of dopri5 and dop853 [default: 1e-8].
    #[arg(long, value_name = "R", value_parser = values::positive, allow_hyphen_values = true)]
    pub rtol: Option<f64>,

    /// Absolute tolerance of dopri5 and dop853 [default: 1e-10].
    #[arg(long, value_name = "A", value_parser = values::positive, allow_hyphen_values = true)]
    pub atol: Option<f64>,

    /// Keep every K-th step (the first and last state are always kept).
    #[arg(long, value_name = "K", value_parser = values::count, default_value = "1", allow_hyphen_values = true)]
    pub record_every: usize,

    /// Most steps the run may take: a fixed-step run that needs more is refused before it
    /// starts, an adaptive one stops with an error when it gets there [default: per system,
    /// about ten seconds of work: 1e7 for the declared systems].
    #[arg(long, value_name = "N", value_parser = values::count, allow_hyphen_values = true)]
    pub max_steps: Option<usize>,

    /// Write the trajectory: CSV (columns t, the state, energy, invariants) or JSON, by extension.
    #[arg(long, value_name = "FILE.csv|FILE.json")]
    pub out: Option<PathBuf>,

    /// Write an SVG picture: state, conservation (log scale), and for tops the nutation curve.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,

    /// Print one JSON object on stdout (keys: system, method, t_end, state_names, final_state,
    /// max_energy_deviation, max_invariant_deviation, steps, wall_time_s, ...).
    #[arg(long)]
    pub json: bool,
}

/// Which crossings of the plane `ep section` keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DirectionArg {
    /// The plane's coordinate increasing.
    Rising,
    /// Decreasing.
    Falling,
    /// Either way.
    Both,
}

/// `ep section`.
#[derive(Debug, Args)]
pub struct SectionArgs {
    /// The system (see `ep list`); a declared one, whose generated energy and invariants fix
    /// the surface.
    pub system: String,

    /// The plane: a state component and its value, e.g. `g3=0`.
    #[arg(long, value_name = "NAME=VALUE", value_parser = values::assignment, allow_hyphen_values = true)]
    pub plane: (String, f64),

    /// Which crossings count.
    #[arg(long, value_enum, default_value = "rising")]
    pub direction: DirectionArg,

    /// Crossings to collect in all.
    #[arg(long, value_name = "N", value_parser = values::count, default_value = "2000", allow_hyphen_values = true)]
    pub count: usize,

    /// Orbits (initial conditions) the crossings are spread over.
    #[arg(long, value_name = "K", value_parser = values::count, default_value = "40", allow_hyphen_values = true)]
    pub orbits: usize,

    /// The energy surface [default: the energy of the base state].
    #[arg(long, value_name = "E", value_parser = values::number, allow_hyphen_values = true)]
    pub energy: Option<f64>,

    /// The base state the initial conditions scatter about; it fixes the invariants
    /// (Casimirs) shared by every orbit [default: the system's default state].
    #[arg(long, value_name = "V1,V2,...", value_parser = state_values, allow_hyphen_values = true)]
    pub state: Option<StateValues>,

    /// The scatter about the base state, relative to its size.
    #[arg(long, value_name = "S", value_parser = values::positive, default_value = "0.3", allow_hyphen_values = true)]
    pub spread: f64,

    /// The seed of the scatter.
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub seed: u64,

    /// The longest time one orbit is followed [default: 100 times the system's run length].
    #[arg(long, value_name = "T", value_parser = values::positive, allow_hyphen_values = true)]
    pub t_max: Option<f64>,

    /// The two state components plotted, e.g. `p1,p2` [default: the first two besides the
    /// plane's].
    #[arg(long, value_name = "X,Y", value_parser = values::name_pair)]
    pub axes: Option<(String, String)>,

    /// Set a parameter of the system (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = values::assignment, allow_hyphen_values = true)]
    pub set: Vec<(String, f64)>,

    /// Method [default: per system].
    #[arg(long, value_name = "M", value_parser = values::method)]
    pub method: Option<Method>,

    /// Step size (the first step for dopri5 and dop853) [default: per system].
    #[arg(long, value_name = "H", value_parser = values::positive, allow_hyphen_values = true)]
    pub dt: Option<f64>,

    /// Relative tolerance of dopri5 and dop853 [default: 1e-10].
    #[arg(long, value_name = "R", value_parser = values::positive, allow_hyphen_values = true)]
    pub rtol: Option<f64>,

    /// Absolute tolerance of dopri5 and dop853 [default: 1e-12].
    #[arg(long, value_name = "A", value_parser = values::positive, allow_hyphen_values = true)]
    pub atol: Option<f64>,

    /// Most steps all orbits together may take [default: per system].
    #[arg(long, value_name = "N", value_parser = values::count, allow_hyphen_values = true)]
    pub max_steps: Option<usize>,

    /// Write the crossings as CSV: orbit, t, the state.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,

    /// Write the section as an SVG scatter plot, one colour per orbit.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,

    /// Print one JSON object on stdout (keys: system, plane, direction, energy, invariants,
    /// points, orbits, short_orbits, energy_drift, steps, wall_time_s).
    #[arg(long)]
    pub json: bool,
}

/// `ep sensitivity`.
#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// The system (see `ep list`).
    pub system: String,

    /// Set a parameter of the system (repeatable), e.g. --set i1=2.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = values::assignment, allow_hyphen_values = true)]
    pub set: Vec<(String, f64)>,

    /// Initial state, comma separated, momenta then advected quantities (the order of `ep list`).
    #[arg(long, value_name = "V1,V2,...", value_parser = state_values, allow_hyphen_values = true)]
    pub state: Option<StateValues>,

    /// Method: rk4, dopri5 or dop853 (adaptive), implicit-midpoint, gauss4, gauss6 [default: per
    /// system].
    #[arg(long, value_name = "M", value_parser = values::method)]
    pub method: Option<Method>,

    /// Step size (the first step for dopri5 and dop853) [default: per system].
    #[arg(long, value_name = "H", value_parser = values::positive, allow_hyphen_values = true)]
    pub dt: Option<f64>,

    /// End time T, from t = 0 [default: per system].
    #[arg(long, value_name = "T", value_parser = values::non_negative, allow_hyphen_values = true)]
    pub t_end: Option<f64>,

    /// Relative tolerance of dopri5 and dop853 [default: 1e-8].
    #[arg(long, value_name = "R", value_parser = values::positive, allow_hyphen_values = true)]
    pub rtol: Option<f64>,

    /// Absolute tolerance of dopri5 and dop853 [default: 1e-10].
    #[arg(long, value_name = "A", value_parser = values::positive, allow_hyphen_values = true)]
    pub atol: Option<f64>,

    /// Most steps the run may take [default: per system].
    #[arg(long, value_name = "N", value_parser = values::count, allow_hyphen_values = true)]
    pub max_steps: Option<usize>,
}

/// `ep stability`.
#[derive(Debug, Args)]
pub struct StabilityArgs {
    /// The system (see `ep list`).
    pub system: String,

    /// Set a parameter of the system or of the equilibrium family (repeatable), e.g. --set spin=5.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = values::assignment, allow_hyphen_values = true)]
    pub set: Vec<(String, f64)>,

    /// The equilibrium: FAMILY,NAME=VALUE,... with FAMILY and the assignments optional, e.g.
    /// `upright,spin=5` or `axis=2,spin=1` (without FAMILY: the system's first family)
    /// [default: the first family, its defaults].
    #[arg(long, value_name = "FAMILY,NAME=VALUE,...", value_parser = values::equilibrium, allow_hyphen_values = true)]
    pub equilibrium: Option<EquilibriumSpec>,

    /// Find every change of stability of the family as NAME (a system or family parameter)
    /// runs from FROM to TO: sampled at --sweep-samples points, every change between
    /// neighbouring samples bisected on the largest real part.
    #[arg(long, value_name = "NAME=FROM..TO", value_parser = values::sweep, allow_hyphen_values = true)]
    pub sweep: Option<SweepSpec>,

    /// Linearize at this state instead of a built-in equilibrium (it must be one).
    #[arg(long, value_name = "V1,V2,...", value_parser = state_values, allow_hyphen_values = true,
          conflicts_with_all = ["equilibrium", "sweep"])]
    pub state: Option<StateValues>,

    /// Relative width of the final bisection bracket of a sweep.
    #[arg(long, value_name = "R", value_parser = values::positive, default_value = "1e-12", allow_hyphen_values = true)]
    pub rtol: f64,

    /// Points a sweep samples on its interval, ends included (a window of other stability
    /// narrower than the spacing between samples is not seen).
    #[arg(long, value_name = "K", default_value_t = 64, requires = "sweep",
          value_parser = clap::value_parser!(u64).range(2..=1_000_000))]
    pub sweep_samples: u64,

    /// Print one JSON object on stdout (keys: eigenvalues as [re, im], and critical for a sweep).
    #[arg(long)]
    pub json: bool,
}

impl MergeArgs {
    /// The request.
    pub fn request(&self) -> MergeRequest {
        MergeRequest {
            parts: self.parts.clone(),
        }
    }
}

impl G2Args {
    /// The request: the ring's options only with `--ring`, the beam's only with `--beam`
    /// (clap refuses them otherwise).
    pub fn request(&self) -> G2Request {
        let r = &self.ring;
        let ring = r.ring.then(|| RingRequest {
            field_index: r.field_index,
            radius: r.radius,
            vertical_amplitude: r.vertical_amplitude,
            radial_amplitude: r.radial_amplitude,
            momentum_offset: r.momentum_offset,
            turns: r.turns,
            quads: r.quads,
            quad_coverage: r.quad_coverage,
            aperture: r.aperture,
            edm: r.edm,
            beam: r.beam.map(|particles| BeamRequest {
                particles,
                sigma_delta: r.sigma_delta,
                sigma_y: r.sigma_y,
                sigma_x: r.sigma_x,
                seed: r.seed,
                threads: r.threads,
                shard: r.shard.clone(),
                checkpoint: r.checkpoint.clone(),
                resume: r.resume.clone(),
            }),
            scan: r.scan.clone(),
        });
        G2Request {
            particle: self.particle.clone(),
            mass_mev: self.mass_mev,
            charge: self.charge,
            anomaly: self.anomaly,
            field: self.field,
            gamma: self.gamma,
            magic: self.magic,
            model: self.model.clone(),
            periods: self.periods,
            ring,
        }
    }

    /// Where the results go.
    pub fn outputs(&self) -> G2Outputs {
        G2Outputs {
            json: self.json,
            plot: self.ring.plot.clone(),
        }
    }
}

impl DemoArgs {
    /// The request.
    pub fn request(&self) -> DemoRequest {
        DemoRequest { t_end: self.t_end }
    }
}

impl ListArgs {
    /// The request (`ep list` takes nothing).
    pub fn request(&self) -> ListRequest {
        ListRequest
    }
}

impl EquationsArgs {
    /// The request.
    pub fn request(&self) -> EquationsRequest {
        EquationsRequest {
            system: self.system.clone(),
        }
    }

    /// Unicode or LaTeX.
    pub fn format(&self) -> EquationFormat {
        if self.latex {
            EquationFormat::Latex
        } else {
            EquationFormat::Unicode
        }
    }
}

impl SimulateArgs {
    /// The request: the built-in system or the declaration file, the settings, the panels
    /// when a picture is asked for, and the terminal's progress bar unless `quiet` or stderr
    /// is not a terminal.
    pub fn request(&self, quiet: bool) -> Result<SimulateRequest, CliError> {
        let system = match (&self.declaration, &self.system) {
            (Some(path), _) => SystemChoice::DeclarationFile(path.clone()),
            (None, Some(name)) => SystemChoice::Builtin(name.clone()),
            (None, None) => {
                return Err(CliError::usage(
                    "ep simulate needs a system name or --declaration FILE.ep",
                ))
            }
        };
        Ok(SimulateRequest {
            system,
            set: self.set.clone(),
            state: self.state.as_ref().map(|s| s.0.clone()),
            method: self.method,
            dt: self.dt,
            t_end: self.t_end,
            rtol: self.rtol,
            atol: self.atol,
            record_every: self.record_every,
            max_steps: self.max_steps,
            panels: self.plot.is_some(),
            progress: (!quiet && std::io::stderr().is_terminal()).then(bar::time_bar),
        })
    }

    /// Where the results go.
    pub fn outputs(&self) -> SimulateOutputs {
        SimulateOutputs {
            out: self.out.clone(),
            plot: self.plot.clone(),
            json: self.json,
        }
    }
}

impl SectionArgs {
    /// The request.
    pub fn request(&self) -> SectionRequest {
        SectionRequest {
            system: self.system.clone(),
            set: self.set.clone(),
            plane: self.plane.clone(),
            crossing: match self.direction {
                DirectionArg::Rising => Crossing::Rising,
                DirectionArg::Falling => Crossing::Falling,
                DirectionArg::Both => Crossing::Both,
            },
            count: self.count,
            orbits: self.orbits,
            energy: self.energy,
            state: self.state.as_ref().map(|s| s.0.clone()),
            spread: self.spread,
            seed: self.seed,
            t_max: self.t_max,
            axes: self.axes.clone(),
            method: self.method,
            dt: self.dt,
            rtol: self.rtol,
            atol: self.atol,
            max_steps: self.max_steps,
        }
    }

    /// Where the results go.
    pub fn outputs(&self) -> SectionOutputs {
        SectionOutputs {
            out: self.out.clone(),
            plot: self.plot.clone(),
            json: self.json,
        }
    }
}

impl SensitivityArgs {
    /// The request.
    pub fn request(&self) -> SensitivityRequest {
        SensitivityRequest {
            system: self.system.clone(),
            set: self.set.clone(),
            state: self.state.as_ref().map(|s| s.0.clone()),
            method: self.method,
            dt: self.dt,
            t_end: self.t_end,
            rtol: self.rtol,
            atol: self.atol,
            max_steps: self.max_steps,
        }
    }
}

impl StabilityArgs {
    /// The request.
    pub fn request(&self) -> StabilityRequest {
        StabilityRequest {
            system: self.system.clone(),
            set: self.set.clone(),
            equilibrium: self.equilibrium.clone(),
            sweep: self.sweep.clone(),
            state: self.state.as_ref().map(|s| s.0.clone()),
            rtol: self.rtol,
            samples: self.sweep_samples as usize,
        }
    }
}
