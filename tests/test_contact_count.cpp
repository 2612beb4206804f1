// One meaning of "contacts of a particle": grains that press on it (a liquid bridge across a gap
// is not a contact) and walls, counted apart; the colour, the pick label and the ParaView field
// all use this count.
#include "measure/contact_count.hpp"

#include <gtest/gtest.h>

using namespace shearbox;

TEST(ContactCount, CountsPressingGrainsAndWallsApart)
{
  Snapshot s;
  s.position.assign(4, Vec3::Zero());
  s.contact_pair = {{0, 1}, {1, 2}, {2, 3}};
  s.normal_force = {5.0, 2.0, 0.0}; // (2, 3): a bridge across a gap
  s.wall_contact = {{0, 0}, {0, 4}, {3, 1}};
  const ContactCounts c = contact_counts(s);
  EXPECT_EQ(c.grains, (std::vector<int>{1, 2, 1, 0}));
  EXPECT_EQ(c.walls, (std::vector<int>{2, 0, 0, 1}));
  EXPECT_EQ(c.total(0), 3);
  EXPECT_EQ(c.total(3), 1);
}
