#include "paraview/paraview_export.hpp"

#include "measure/contact_count.hpp"
#include "util/sync_to_disk.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <regex>

namespace shearbox::paraview
{
namespace
{
namespace fs = std::filesystem;

vtkSmartPointer<vtkDoubleArray> vector_array(const char* name, const std::vector<Vec3>& values,
                                             std::size_t count)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(3);
  array->SetNumberOfTuples(static_cast<vtkIdType>(count));
  for (std::size_t i = 0; i < count; ++i)
  {
    const Vec3 v = i < values.size() ? values[i] : Vec3::Zero();
    array->SetTuple3(static_cast<vtkIdType>(i), v.x(), v.y(), v.z());
  }
  return array;
}

vtkSmartPointer<vtkDoubleArray> scalar_array(const char* name, const std::vector<double>& values)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    array->SetValue(static_cast<vtkIdType>(i), values[i]);
  return array;
}

vtkSmartPointer<vtkPolyData> particles_of(const Snapshot& s)
{
  const std::size_t n = s.position.size();
  auto data = vtkSmartPointer<vtkPolyData>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto vertices = vtkSmartPointer<vtkCellArray>::New();
  const ContactCounts counts = contact_counts(s);
  std::vector<double> contacts(n), grain_contacts(n), wall_contacts(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    contacts[i] = counts.total(i);
    grain_contacts[i] = counts.grains[i];
    wall_contacts[i] = counts.walls[i];
  }
  auto id = vtkSmartPointer<vtkIntArray>::New();
  id->SetName("id");
  for (std::size_t i = 0; i < n; ++i)
  {
    const vtkIdType k = points->InsertNextPoint(s.position[i].data());
    vertices->InsertNextCell(1, &k);
    id->InsertNextValue(static_cast<int>(i));
  }
  data->SetPoints(points);
  data->SetVerts(vertices);
  auto* fields = data->GetPointData();
  fields->AddArray(id);
  if (s.grain.size() == n) // clumps: the grain each sphere belongs to
  {
    auto grain = vtkSmartPointer<vtkIntArray>::New();
    grain->SetName("grain");
    for (std::int64_t g : s.grain)
      grain->InsertNextValue(static_cast<int>(g));
    fields->AddArray(grain);
  }
  fields->AddArray(scalar_array("radius", s.radius));
  fields->AddArray(vector_array("velocity", s.velocity, n));
  fields->AddArray(vector_array("spin", s.spin, n));
  fields->AddArray(vector_array("displacement", s.displacement, n));
  fields->AddArray(scalar_array("contact_count", contacts)); // grains + walls, as in the app
  fields->AddArray(scalar_array("grain_contact_count", grain_contacts));
  fields->AddArray(scalar_array("wall_contact_count", wall_contacts));
  return data;
}

vtkSmartPointer<vtkPolyData> contacts_of(const Snapshot& s)
{
  auto data = vtkSmartPointer<vtkPolyData>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  for (const auto& p : s.position)
    points->InsertNextPoint(p.data());
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& pair : s.contact_pair)
  {
    const vtkIdType ends[2] = {pair[0], pair[1]};
    lines->InsertNextCell(2, ends);
  }
  data->SetPoints(points);
  data->SetLines(lines);
  const std::size_t c = s.contact_pair.size();
  auto* fields = data->GetCellData();
  fields->AddArray(scalar_array("normal_force", s.normal_force));
  fields->AddArray(vector_array("shear_force", s.shear_force, c));
  fields->AddArray(vector_array("rolling_moment", s.rolling_moment, c));
  if (s.bridge_force.size() == c) // liquid bridges' pull (0 for dry contacts)
    fields->AddArray(scalar_array("bridge_force", s.bridge_force));
  fields->AddArray(vector_array("contact_normal", s.contact_normal, c));
  fields->AddArray(vector_array("contact_point", s.contact_point, c));
  return data;
}

vtkSmartPointer<vtkPolyData> walls_of(const Snapshot& s)
{
  auto data = vtkSmartPointer<vtkPolyData>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto quads = vtkSmartPointer<vtkCellArray>::New();
  auto names = vtkSmartPointer<vtkStringArray>::New();
  names->SetName("name");
  std::vector<double> force(s.walls.size(), 0.0);
  for (std::size_t k = 0; k < s.wall_contact.size() && k < s.wall_normal_force.size(); ++k)
  {
    const auto wall = static_cast<std::size_t>(s.wall_contact[k][1]);
    if (wall < force.size())
      force[wall] += s.wall_normal_force[k];
  }
  for (const auto& w : s.walls)
  {
    const Vec3 corners[4] = {w.origin, w.origin + w.edge_u, w.origin + w.edge_u + w.edge_v,
                             w.origin + w.edge_v};
    vtkIdType ids[4];
    for (int k = 0; k < 4; ++k)
      ids[k] = points->InsertNextPoint(corners[k].data());
    quads->InsertNextCell(4, ids);
    names->InsertNextValue(w.name);
  }
  data->SetPoints(points);
  data->SetPolys(quads);
  data->GetCellData()->AddArray(names);
  data->GetCellData()->AddArray(scalar_array("normal_force", force));
  return data;
}

void write_polydata(vtkPolyData* data, const fs::path& path)
{
  auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  writer->SetInputData(data);
  writer->SetFileName(path.c_str());
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1)
    throw ExportError(fmt::format("cannot write '{}'", path.string()));
}

void write_collection(const fs::path& path, const std::vector<std::pair<double, std::string>>& entries)
{
  std::ofstream out(path);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  for (const auto& [time, file] : entries)
    out << fmt::format("    <DataSet timestep=\"{:.6g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", time,
                       file);
  out << "  </Collection>\n</VTKFile>\n";
  out.close();
  if (!out)
    throw ExportError(fmt::format("cannot write '{}'", path.string()));
}
} // namespace

ExportReport export_snapshots(const std::vector<Snapshot>& snapshots, const fs::path& directory,
                              bool overwrite)
{
  if (snapshots.empty())
    throw ExportError("the results file holds no snapshots to export");
  std::vector<std::string> names = {"particles.pvd", "contacts.pvd", "walls.pvd"};
  for (std::size_t k = 0; k < snapshots.size(); ++k)
    for (const char* kind : {"particles", "contacts", "walls"})
      names.push_back(fmt::format("{}_{:03d}.vtp", kind, k));
  if (!overwrite)
    for (const auto& name : names)
      if (fs::exists(directory / name))
        throw ExportError(fmt::format("'{}' already exists; pass --overwrite to replace the export",
                                      (directory / name).string()));
  std::error_code error;
  fs::create_directories(directory, error);
  if (error || !fs::is_directory(directory))
    throw ExportError(fmt::format("cannot create directory '{}'", directory.string()));

  const fs::path temp = directory / fmt::format(".export-tmp-{}", getpid());
  fs::create_directories(temp, error);
  if (error)
    throw ExportError(fmt::format("cannot write into '{}': {}", directory.string(), error.message()));
  try
  {
    std::vector<std::pair<double, std::string>> particles, contacts, walls;
    for (std::size_t k = 0; k < snapshots.size(); ++k)
    {
      const Snapshot& s = snapshots[k];
      const double mm = 1e3 * s.shear_displacement;
      const auto name = [k](const char* kind) { return fmt::format("{}_{:03d}.vtp", kind, k); };
      write_polydata(particles_of(s), temp / name("particles"));
      write_polydata(contacts_of(s), temp / name("contacts"));
      write_polydata(walls_of(s), temp / name("walls"));
      particles.emplace_back(mm, name("particles"));
      contacts.emplace_back(mm, name("contacts"));
      walls.emplace_back(mm, name("walls"));
    }
    write_collection(temp / "particles.pvd", particles);
    write_collection(temp / "contacts.pvd", contacts);
    write_collection(temp / "walls.pvd", walls);
  }
  catch (...)
  {
    fs::remove_all(temp, error);
    throw;
  }
  ExportReport report;
  report.snapshots = snapshots.size();
  try
  {
    for (const auto& name : names)
      sync_to_disk(temp / name);
  }
  catch (const std::runtime_error& e)
  {
    fs::remove_all(temp, error);
    throw ExportError(e.what());
  }
  // An earlier export of more snapshots leaves numbered files beyond these: they would join the
  // new ones in ParaView's file series, so --overwrite removes them (only files of the export's own names).
  static const std::regex earlier(R"((particles|contacts|walls)_[0-9]{3,}\.vtp)");
  if (overwrite)
    for (const auto& entry : fs::directory_iterator(directory, error))
      if (const std::string name = entry.path().filename().string();
          std::regex_match(name, earlier) && std::find(names.begin(), names.end(), name) == names.end())
        fs::remove(entry.path(), error);
  for (const auto& name : names)
  {
    fs::rename(temp / name, directory / name, error);
    if (error)
    {
      fs::remove_all(temp, error);
      throw ExportError(fmt::format("cannot move '{}' into '{}'", name, directory.string()));
    }
    report.files.push_back(directory / name);
  }
  fs::remove_all(temp, error);
  return report;
}
} // namespace shearbox::paraview
