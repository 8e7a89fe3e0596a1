//! Peers on the same input: the ahrs crate's Madgwick and Mahony IMU updates, f32.
//! Parameters: ahrs' own defaults (Madgwick beta 0.1; Mahony kp 0.5, ki 0), the sequence's
//! sample period. The checksum covers the quaternion (w, i, j, k) after every update.
use super::{base, check_steps, time_steps, Harness, Kind, StepOut, Stepper, DT_S};
use ahrs::{Ahrs, Madgwick, Mahony};
use nalgebra::Vector3;

struct Peer<A>(A);

impl<A: Ahrs<f32>> Stepper<f32> for Peer<A> {
    #[inline(always)]
    fn step(&mut self, a: [f32; 3], g: [f32; 3]) -> StepOut<f32> {
        let gyro = Vector3::new(g[0], g[1], g[2]);
        let acc = Vector3::new(a[0], a[1], a[2]);
        match self.0.update_imu(&gyro, &acc) {
            Ok(q) => StepOut {
                v: [q.w, q.i, q.j, q.k],
                flags: 0,
            },
            Err(_) => StepOut {
                v: [0.0; 4],
                flags: 1,
            },
        }
    }
}

fn madgwick_new() -> Peer<Madgwick<f32>> {
    Peer(Madgwick::new(DT_S as f32, 0.1))
}
fn mahony_new() -> Peer<Mahony<f32>> {
    Peer(Mahony::new(DT_S as f32, 0.5, 0.0))
}

pub fn madgwick<H: Harness>(h: &mut H) {
    base::<f32, H>(h);
    time_steps::<f32, _, H>(h, Kind::Step, "ahrs Madgwick IMU", &mut madgwick_new(), 0);
    check_steps::<f32, _, H>(h, "ahrs Madgwick IMU", &mut madgwick_new(), 4, 0);
}

pub fn mahony<H: Harness>(h: &mut H) {
    base::<f32, H>(h);
    time_steps::<f32, _, H>(h, Kind::Step, "ahrs Mahony IMU", &mut mahony_new(), 0);
    check_steps::<f32, _, H>(h, "ahrs Mahony IMU", &mut mahony_new(), 4, 0);
}
