#pragma once
// 3D detections in the AB3DMOT layout (detections/pointrcnn_<Class>/SSSS.txt): one detection a
// line, comma-separated,
//
//   frame,type,x1,y1,x2,y2,score,h,w,l,x,y,z,rotation_y,alpha
//
// type 1 Pedestrian, 2 Car, 3 Cyclist; (x1, y1, x2, y2) the projected box in image_02 pixels;
// score an unnormalised confidence (higher is better); the 3D box in the camera convention of
// the labels (bottom centre in rectified camera coordinates, rotation_y). Read into Object3D in
// the LiDAR frame with the conversion of kitti_label.hpp.

#include <filesystem>
#include <optional>
#include <vector>

#include "liotrack/io/calibration.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

/// AB3DMOT type code of a class: Pedestrian 1, Car 2, Cyclist 3; nullopt for any other class.
std::optional<int> ab3dmot_type_code(ObjectClass cls);
/// Inverse of ab3dmot_type_code(); nullopt for an unknown code.
std::optional<ObjectClass> ab3dmot_class(int code);

/// Every detection of a file, in file order, as objects in the LiDAR frame (id -1, frame set,
/// image_box, score and alpha from the file). Blank lines are skipped; a wrong column count,
/// an unknown type code or a value that is not a finite number is an InputError naming the
/// line and field.
std::vector<Object3D> read_kitti_detections(const std::filesystem::path& path, const Camera& camera);

/// Writes objects of the classes Pedestrian, Car and Cyclist (std::invalid_argument for
/// another class) in the same layout; image_box when present, else the projection of the box
/// ((-1, -1, -1, -1) when it has none); alpha recomputed from the box.
void write_kitti_detections(const std::filesystem::path& path, const std::vector<Object3D>& detections,
                            const Camera& camera);

/// Groups objects by their frame: result[f] holds those with frame == f, in input order
/// (size: max frame + 1, or `num_frames` when larger). Negative frames are an
/// std::invalid_argument.
std::vector<std::vector<Object3D>> group_by_frame(const std::vector<Object3D>& objects,
                                                  std::size_t num_frames = 0);

}  // namespace liotrack
