// Small ASF/AMC/BVH texts for the mocap tests, written to temp files.
#pragma once

#include <Eigen/Geometry>

#include <numbers>
#include <string>

namespace conetrack::mocap::testing {

// The rotation by `degrees` about `axis`, written out independently of the
// readers for hand-computed expectations.
inline Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, axis).toRotationMatrix();
}
inline const Eigen::Vector3d kX = Eigen::Vector3d::UnitX();
inline const Eigen::Vector3d kY = Eigen::Vector3d::UnitY();
inline const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();

// root -> hip (no dof) -> thigh (rx ry rz) -> shin (rx); lines numbered in
// the comments where tests refer to them. Length unit 0.5: 1 unit = 50.8 mm.
inline std::string SmallAsf() {
  return ":version 1.10\n"              // 1
         ":name TEST\n"                 // 2
         ":units\n"                     // 3
         "  mass 1.0\n"                 // 4
         "  length 0.5\n"               // 5
         "  angle deg\n"                // 6
         ":documentation\n"             // 7
         "  anything: goes here\n"      // 8
         ":root\n"                      // 9
         "  order TX TY TZ RX RY RZ\n"  // 10
         "  axis XYZ\n"                 // 11
         "  position 0 0 0\n"           // 12
         "  orientation 0 0 0\n"        // 13
         ":bonedata\n"                  // 14
         "  begin\n"                    // 15
         "    id 1\n"                   // 16
         "    name hip\n"               // 17
         "    direction 1 0 0\n"        // 18
         "    length 2\n"               // 19
         "    axis 0 0 0 XYZ\n"         // 20
         "  end\n"                      // 21
         "  begin\n"                    // 22
         "    id 2\n"                   // 23
         "    name thigh\n"             // 24
         "    direction 0 -1 0\n"       // 25
         "    length 8\n"               // 26
         "    axis 0 0 20 XYZ\n"        // 27
         "    dof rx ry rz\n"           // 28
         "    limits (-160.0 20.0)\n"   // 29
         "           (-70.0 70.0)\n"    // 30
         "           (-60.0 70.0)\n"    // 31
         "  end\n"                      // 32
         "  begin\n"                    // 33
         "    id 3\n"                   // 34
         "    name shin\n"              // 35
         "    direction 0 -1 0\n"       // 36
         "    length 7\n"               // 37
         "    axis 0 0 20 XYZ\n"        // 38
         "    dof rx\n"                 // 39
         "    limits (-10.0 170.0)\n"   // 40
         "  end\n"                      // 41
         ":hierarchy\n"                 // 42
         "  begin\n"                    // 43
         "    root hip\n"               // 44
         "    hip thigh\n"              // 45
         "    thigh shin\n"             // 46
         "  end\n";                     // 47
}

// Two frames for SmallAsf(), lines numbered.
inline std::string SmallAmc() {
  return "#!OML:ASF small.asf\n"   // 1
         ":FULLY-SPECIFIED\n"      // 2
         ":DEGREES\n"              // 3
         "1\n"                     // 4
         "root 1 17 2 0 0 0\n"     // 5
         "thigh 10 0 0\n"          // 6
         "shin 20\n"               // 7
         "2\n"                     // 8
         "shin 30\n"               // 9
         "root 1.5 17 2 0 90 0\n"  // 10
         "thigh 0 0 -10\n";        // 11
}

// Root with 6 channels, one joint with 3, an End Site; 3 frames. Lines numbered.
inline std::string SmallBvh() {
  return "HIERARCHY\n"                                                                 // 1
         "ROOT Hips\n"                                                                 // 2
         "{\n"                                                                         // 3
         "\tOFFSET 0 0 0\n"                                                            // 4
         "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
         "\tJOINT Leg\n"                                                               // 6
         "\t{\n"                                                                       // 7
         "\t\tOFFSET 0 -40 0\n"                                                        // 8
         "\t\tCHANNELS 3 Yrotation Xrotation Zrotation\n"                              // 9
         "\t\tEnd Site\n"                                                              // 10
         "\t\t{\n"                                                                     // 11
         "\t\t\tOFFSET 0 -45 5\n"                                                      // 12
         "\t\t}\n"                                                                     // 13
         "\t}\n"                                                                       // 14
         "}\n"                                                                         // 15
         "MOTION\n"                                                                    // 16
         "Frames: 3\n"                                                                 // 17
         "Frame Time: 0.0333333\n"                                                     // 18
         "1 90 2 0 0 0 0 0 0\n"                                                        // 19
         "1 90 3 10 20 30 40 50 60\n"                                                  // 20
         "1 90 4 -10 -20 -30 5 -5 15\n";                                               // 21
}

}  // namespace conetrack::mocap::testing
