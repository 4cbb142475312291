#pragma once
// HDF5 + XDMF output of an FE run (docs/theory.md §10), through core::H5File / core::write_xdmf:
//   /meta                         run attributes (core::write_run_meta)
//   /mesh/nodes (n,2), /mesh/connectivity (e,npe), attribute element_type,
//   /mesh/gauss_points (e,gp,2) (attribute gauss_points = gp), /mesh/node_sets/<name>
//   A mixed mesh (attribute element_type "T3+Q4" or "Q8+T6") has ragged arrays instead:
//   /mesh/connectivity (sum of npe) flat, /mesh/element_offsets (e+1) into it,
//   /mesh/xdmf_topology (XDMF Mixed: type id then nodes, per cell), /mesh/gauss_points
//   (points,2) and /mesh/point_offsets (e+1); Gauss-point fields are then (points, ...).
//   /series/<name>                1-D, one entry per call of series()
//   /fields/<k>/displacement (n,2), velocity (n,2)             nodal
//   /fields/<k>/stress (e,gp,4), strain (e,gp,4)               Gauss points, (xx,yy,xy,zz)
//   /fields/<k>/plastic_strain (e,gp)                          accumulated equivalent
//                                 (mixed mesh: (points,4), (points))
//   /fields/<k>/cell/<name> (e)   element averages indexed by run.xmf for ParaView:
//        sxx syy sxy szz von_mises strain_invariant (sqrt of J2 of the strain deviator)
//        plastic_strain
//   Second-gradient model (write_second_gradient before write_fields):
//   /fields/<k>/relaxed_gradient (e,gp,4)   psi_xx psi_xy psi_yx psi_yy  (psi_ij ~ du_i/dx_j)
//   /fields/<k>/double_stress (e,gp,8)      Sigma_ijk, index 4i + 2j + k
//   /fields/<k>/multiplier (e,4)            lambda_ij of each element
//   /fields/<k>/cell/psi_xx .. psi_yy, double_stress_norm (sqrt(Sigma_ijk Sigma_ijk))
// attribute time on /fields/<k>. The XDMF index is rewritten after every output.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/h5_file.hpp"
#include "core/xdmf.hpp"
#include "fem/model.hpp"
#include "fem/second_gradient.hpp"

namespace fdem::fem {

// Writes /mesh (nodes, connectivity, element type, Gauss points, node sets) to h5.
// Shared by FeOutput and the coupled writers.
void write_mesh(core::H5File& h5, const FeModel& model);

// Dimensions of a Gauss-point dataset with `components` values per point (0: a scalar):
// (e, gp[, c]) on a pure mesh, (points[, c]) on a mixed one.
std::vector<std::uint64_t> point_dims(const FeModel& model, int components);

// The XDMF grid of the mesh (topology from write_mesh's datasets, geometry from
// geometry_dataset), without attributes.
core::XdmfGrid mesh_grid(const FeModel& model, const std::string& geometry_dataset);

class FeOutput {
 public:
  // Creates dir/run.h5 and dir/run.xmf, writes /meta and /mesh.
  FeOutput(const std::string& dir, const FeModel& model, const std::string& case_path,
           const std::string& case_text, int threads);
  // Continues dir/run.h5 and dir/run.xmf as a restart left them (core::restore_output),
  // with the XDMF steps written so far.
  FeOutput(const std::string& dir, const FeModel& model, std::vector<core::XdmfStep> steps);
  const std::vector<core::XdmfStep>& xdmf_steps() const { return steps_; }
  core::H5File& file() { return h5_; }
  void write_fields(double time, std::span<const double> u, std::span<const double> v,
                    std::span<const MaterialState> states);
  // The second-gradient fields of unknowns x (u, psi, lambda) into the next output step:
  // call just before write_fields.
  void write_second_gradient(const SecondGradient& sg, std::span<const double> x);
  void series(const std::string& name, double value) { h5_.append("/series/" + name, value); }
  void status(const std::string& s) { h5_.attribute("/meta", "status", s); }
  void flush() { h5_.flush(); }
  void close() { h5_.close(); }
  int n_outputs() const { return static_cast<int>(steps_.size()); }
  const std::string& h5_path() const { return h5_.path(); }

 private:
  const FeModel* model_;
  core::H5File h5_;
  std::string xmf_;
  std::vector<core::XdmfStep> steps_;
  std::vector<core::XdmfAttribute> pending_;  // of write_second_gradient, for the next grid
};

// Von Mises stress of (xx, yy, xy, zz) and sqrt(J2) of a strain deviator (xx, yy, xy, zz).
double von_mises(const Vec4& s);
double strain_invariant(const Vec4& e);

}  // namespace fdem::fem
