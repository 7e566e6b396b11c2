//! Print the equations `#[euler_poincare]` derived for every system (Unicode; `--latex` for
//! LaTeX): `cargo run -p ep-systems --example equations`.

use ep_core::{EulerPoincare, FirstOrder};
use ep_systems::*;

fn show<const N: usize>(name: &str, s: &impl EulerPoincare<N>, latex: bool) {
    println!("== {name}");
    println!(
        "{}\n",
        if latex {
            s.equations_latex()
        } else {
            s.info().equations_unicode
        }
    );
}

fn main() {
    let latex = std::env::args().any(|a| a == "--latex");
    show("free rigid body", &FreeRigidBody::default(), latex);
    show("heavy top", &HeavyTop::default(), latex);
    show("Lagrange top", &LagrangeTop::default(), latex);
    show("Kovalevskaya top", &KovalevskayaTop::default(), latex);
    show("Kirchhoff", &Kirchhoff::default(), latex);
    show("rigid body on so(4)", &RigidBodySo4::default(), latex);
    show("Manakov top", &ManakovTop::default(), latex);
    let p = FreeSpinningParticle::default();
    println!("== free spinning particle");
    println!(
        "{}\n",
        if latex {
            p.equations_latex()
        } else {
            p.info().equations_unicode
        }
    );
}
