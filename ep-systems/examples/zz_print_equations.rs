use ep_core::EulerPoincare;
use ep_core::LiePoisson;
use ep_systems::*;
fn show<const N: usize, S: EulerPoincare<N>>(s: &S) {
    let i = s.info();
    println!("===== {} =====\nUNICODE:\n{}\nLAGR:\n{}\nLATEX:\n{}\nconserved {:?} legendre {:?}\n", i.name, i.equations_unicode, i.lagrangian_unicode, s.equations_latex(), i.conserved, i.legendre);
}
fn main() {
    show(&FreeRigidBody::default());
    show(&HeavyTop::default());
    show(&LagrangeTop::default());
    show(&KovalevskayaTop::default());
    show(&Kirchhoff::default());
    show(&RigidBodySo4::default());
    show(&ManakovTop::default());
}
