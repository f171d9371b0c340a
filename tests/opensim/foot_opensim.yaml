# footfe model file for the OpenSim gait2392 right-foot bones (../shared/anatomy, not in the repository).
# The files are in mm in OpenSim's frame (+x anterior, +y up, +z lateral); the transform turns them into
# footfe's (x, y, z) = (x, -z, y) and lifts them by 20 mm so that the ground z = 0 is 6 mm below the lowest
# bone, as in tests/test_mesh_opensim.c. distal_phalanx2_rvs.obj is left out: it is not manifold (three
# pieces). cuboid_rv.obj and distal_phalanx4_rvs.obj cross themselves: mesh with --tolerate-self-crossing.
# No ligaments (their attachment points would have to be digitised on these bones); two load regions.
format: footfe-foot-1
units: {length: mm, force: N, stress: MPa, time: s}
frame: "right foot; x heel->toes (anterior), y medial, z up; ground z = 0"

bones:
  - {name: calcaneus, file: ../../../shared/anatomy/opensim_gait2392_right/calcaneous_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: talus, file: ../../../shared/anatomy/opensim_gait2392_right/talus_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: navicular, file: ../../../shared/anatomy/opensim_gait2392_right/navicular_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: cuboid, file: ../../../shared/anatomy/opensim_gait2392_right/cuboid_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: cuneiform_medial, file: ../../../shared/anatomy/opensim_gait2392_right/first_cuneiform_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: cuneiform_intermediate, file: ../../../shared/anatomy/opensim_gait2392_right/second_cuneiform_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: cuneiform_lateral, file: ../../../shared/anatomy/opensim_gait2392_right/third_cuneiform_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: metatarsal_1, file: ../../../shared/anatomy/opensim_gait2392_right/metatarsal1_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: metatarsal_2, file: ../../../shared/anatomy/opensim_gait2392_right/metatarsal2_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: metatarsal_3, file: ../../../shared/anatomy/opensim_gait2392_right/metatarsal3_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: metatarsal_4, file: ../../../shared/anatomy/opensim_gait2392_right/metatarsal4_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: metatarsal_5, file: ../../../shared/anatomy/opensim_gait2392_right/metatarsal5_rv.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: prox_phalanx_1, file: ../../../shared/anatomy/opensim_gait2392_right/prox_phalanx1_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: prox_phalanx_2, file: ../../../shared/anatomy/opensim_gait2392_right/prox_phalanx2_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: prox_phalanx_3, file: ../../../shared/anatomy/opensim_gait2392_right/prox_phalanx3_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: prox_phalanx_4, file: ../../../shared/anatomy/opensim_gait2392_right/prox_phalanx4_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: prox_phalanx_5, file: ../../../shared/anatomy/opensim_gait2392_right/prox_phalanx5_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: mid_phalanx_2, file: ../../../shared/anatomy/opensim_gait2392_right/mid_phalanx2_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: mid_phalanx_3, file: ../../../shared/anatomy/opensim_gait2392_right/mid_phalanx3_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: mid_phalanx_4, file: ../../../shared/anatomy/opensim_gait2392_right/mid_phalanx4_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: mid_phalanx_5, file: ../../../shared/anatomy/opensim_gait2392_right/mid_phalanx5_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: distal_phalanx_1, file: ../../../shared/anatomy/opensim_gait2392_right/distal_phalanx1_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: distal_phalanx_3, file: ../../../shared/anatomy/opensim_gait2392_right/distal_phalanx3_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: distal_phalanx_4, file: ../../../shared/anatomy/opensim_gait2392_right/distal_phalanx4_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}
  - {name: distal_phalanx_5, file: ../../../shared/anatomy/opensim_gait2392_right/distal_phalanx5_rvs.obj, scale: 1.0, transform: [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 20]]}

articulations:
  - [talus, calcaneus]
  - [talus, navicular]
  - [calcaneus, cuboid]
  - [navicular, cuneiform_medial]
  - [navicular, cuneiform_intermediate]
  - [navicular, cuneiform_lateral]
  - [cuneiform_medial, cuneiform_intermediate]
  - [cuneiform_intermediate, cuneiform_lateral]
  - [cuneiform_lateral, cuboid]
  - [cuneiform_medial, metatarsal_1]
  - [cuneiform_intermediate, metatarsal_2]
  - [cuneiform_lateral, metatarsal_3]
  - [cuboid, metatarsal_4]
  - [cuboid, metatarsal_5]
  - [metatarsal_1, prox_phalanx_1]
  - [metatarsal_2, prox_phalanx_2]
  - [metatarsal_3, prox_phalanx_3]
  - [metatarsal_4, prox_phalanx_4]
  - [metatarsal_5, prox_phalanx_5]
  - [prox_phalanx_2, mid_phalanx_2]
  - [prox_phalanx_3, mid_phalanx_3]
  - [prox_phalanx_4, mid_phalanx_4]
  - [prox_phalanx_5, mid_phalanx_5]
  - [prox_phalanx_1, distal_phalanx_1]
  - [mid_phalanx_3, distal_phalanx_3]
  - [mid_phalanx_4, distal_phalanx_4]
  - [mid_phalanx_5, distal_phalanx_5]

fat_pad:
  covers:
    - {bone: calcaneus, aspect: plantar}
    - {bone: metatarsal_4, aspect: plantar}
    - {bone: metatarsal_5, aspect: plantar}
    - {bone: metatarsal_1, aspect: plantar_head}
    - {bone: metatarsal_2, aspect: plantar_head}
    - {bone: metatarsal_3, aspect: plantar_head}
  ground_z: 0.0
  side_margin: 4.0

regions:
  AJL:   # talar dome: the talus's highest vertex
    - {bone: talus, at: [51.913, 14.927, 77.45], radius: 12.0, weight: 1.0}
  TS:    # Achilles insertion: the calcaneus's most posterior vertex
    - {bone: calcaneus, at: [-7.203, 5.191, 31.979], radius: 8.0, weight: 1.0}

# the bones the dimensions are measured on: the hallux is the distal phalanx here (the default
# foot's toe_1 is the whole toe)
landmarks:
  hallux: distal_phalanx_1
