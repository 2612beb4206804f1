// `shearbox export RESULTS.h5 --vtk DIR`: the files load with VTK's own XML readers (what
// ParaView uses), hold every particle, contact and wall with their fields, and a second export
// never replaces the first unasked.
#include "cli_process.hpp"
#include "io/results_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <regex>

namespace
{
namespace fs = std::filesystem;
using namespace shearbox;
using namespace shearbox::test_support;

fs::path fixture() { return fs::path(SHEARBOX_SOURCE_DIR) / "tests" / "data" / "demo_results.h5"; }

vtkSmartPointer<vtkPolyData> load(const fs::path& path)
{
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  EXPECT_TRUE(reader->CanReadFile(path.c_str())) << path;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkSmartPointer<vtkPolyData> data = reader->GetOutput();
  return data;
}

/// The files a .pvd collection lists, in order.
std::vector<std::string> collection(const fs::path& pvd)
{
  const std::string text = read_file(pvd);
  std::vector<std::string> files;
  const std::regex entry("file=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it)
    files.push_back((*it)[1]);
  return files;
}

TEST(ParaViewExport, FilesLoadAndHoldEverySnapshot)
{
  const RunResult result = read_results(fixture());
  ASSERT_FALSE(result.snapshots.empty());
  TempDir dir;
  const Outcome o = run_shearbox(dir.path(), {"export", fixture().string(), "--vtk", "vtk"});
  ASSERT_EQ(o.exit_code, 0) << shown(o);

  const auto particles = collection(dir / "vtk" / "particles.pvd");
  const auto contacts = collection(dir / "vtk" / "contacts.pvd");
  const auto walls = collection(dir / "vtk" / "walls.pvd");
  ASSERT_EQ(particles.size(), result.snapshots.size());
  ASSERT_EQ(contacts.size(), result.snapshots.size());
  ASSERT_EQ(walls.size(), result.snapshots.size());
  EXPECT_NE(read_file(dir / "vtk" / "particles.pvd").find("timestep=\"4"), std::string::npos)
    << "time = shear displacement in mm";

  for (std::size_t k = 0; k < result.snapshots.size(); ++k)
  {
    const Snapshot& s = result.snapshots[k];
    const auto p = load(dir / "vtk" / particles[k]);
    ASSERT_EQ(p->GetNumberOfPoints(), static_cast<vtkIdType>(s.position.size()));
    EXPECT_EQ(p->GetNumberOfVerts(), p->GetNumberOfPoints());
    for (const char* field : {"id", "radius", "velocity", "spin", "displacement", "contact_count",
                              "grain_contact_count", "wall_contact_count"})
      EXPECT_NE(p->GetPointData()->GetArray(field), nullptr) << field;
    const vtkIdType last = p->GetNumberOfPoints() - 1;
    EXPECT_DOUBLE_EQ(p->GetPointData()->GetArray("radius")->GetTuple1(last), s.radius.back());
    EXPECT_DOUBLE_EQ(p->GetPoint(last)[2], s.position.back().z());
    EXPECT_DOUBLE_EQ(p->GetPointData()->GetArray("displacement")->GetComponent(last, 0),
                     s.displacement.back().x());

    const auto c = load(dir / "vtk" / contacts[k]);
    ASSERT_EQ(c->GetNumberOfLines(), static_cast<vtkIdType>(s.contact_pair.size()));
    auto* force = c->GetCellData()->GetArray("normal_force");
    ASSERT_NE(force, nullptr);
    for (std::size_t j = 0; j < s.normal_force.size(); j += 17)
      EXPECT_DOUBLE_EQ(force->GetTuple1(static_cast<vtkIdType>(j)), s.normal_force[j]);
    for (const char* field : {"shear_force", "rolling_moment", "contact_normal", "contact_point"})
      EXPECT_NE(c->GetCellData()->GetArray(field), nullptr) << field;

    const auto w = load(dir / "vtk" / walls[k]);
    EXPECT_EQ(w->GetNumberOfPolys(), static_cast<vtkIdType>(s.walls.size()));
  }
}

TEST(ParaViewExport, SecondExportNeedsOverwrite)
{
  TempDir dir;
  ASSERT_EQ(run_shearbox(dir.path(), {"export", fixture().string(), "--vtk", "vtk"}).exit_code, 0);
  const auto before = fs::last_write_time(dir / "vtk" / "particles_000.vtp");
  const Outcome again = run_shearbox(dir.path(), {"export", fixture().string(), "--vtk", "vtk"});
  EXPECT_EQ(again.exit_code, 3) << shown(again);
  EXPECT_TRUE(mentions(again.err, {"already exists", "--overwrite"})) << shown(again);
  EXPECT_EQ(fs::last_write_time(dir / "vtk" / "particles_000.vtp"), before);
  const Outcome forced = run_shearbox(dir.path(), {"export", fixture().string(), "--vtk", "vtk", "--overwrite"});
  EXPECT_EQ(forced.exit_code, 0) << shown(forced);
  // Nothing but the export is left behind (no temporary folder).
  for (const auto& entry : fs::directory_iterator(dir / "vtk"))
    EXPECT_NE(entry.path().filename().string().rfind(".export-tmp", 0), 0u) << entry.path();
  // An earlier export of more snapshots: its numbered files beyond this one's would join the
  // series ParaView reads, so --overwrite removes them, and nothing else.
  std::ofstream(dir / "vtk" / "particles_050.vtp") << "an older export's";
  std::ofstream(dir / "vtk" / "notes.txt") << "mine";
  ASSERT_EQ(run_shearbox(dir.path(), {"export", fixture().string(), "--vtk", "vtk", "--overwrite"}).exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / "vtk" / "particles_050.vtp"));
  EXPECT_TRUE(fs::exists(dir / "vtk" / "notes.txt"));
}

TEST(ParaViewExport, FileWithoutSnapshotsIsRefused)
{
  TempDir dir;
  RunResult r;
  r.info.status = "complete";
  write_results(dir / "none.h5", r, false);
  const Outcome o = run_shearbox(dir.path(), {"export", "none.h5", "--vtk", "vtk"});
  EXPECT_EQ(o.exit_code, 3) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"none.h5", "no snapshots"})) << shown(o);
}
} // namespace
