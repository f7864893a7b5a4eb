// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class pqBEHullMarkerPropertyWidget
 * @brief The "Hull Marker" group of the Fiber Hull representation: ParaView's handle widget
 * plus a "Click to Place on Hull" toggle.
 *
 * While the toggle is on, a plain left click on the render view (press and release within
 * a few pixels, no modifier key, so rotating the camera still works) picks the hull surface
 * under the cursor and moves MarkerPosition there, in one undo step that also switches
 * CutawayMode from None to Marker. A click that lands on something else (a fiber seen through
 * the cut, the background) leaves the marker where it is. The pick is a hardware selection
 * of the hull's cells plus ParaView's PickingHelper ray/cell intersection, so it works in
 * client-server too (the helper runs where the data is).
 *
 * Used through `panel_widget="BEHullMarker"` on a property group with a WorldPosition
 * property; only built when ParaView's Qt components are found.
 */
#ifndef pqBEHullMarkerPropertyWidget_h
#define pqBEHullMarkerPropertyWidget_h

#include "pqHandlePropertyWidget.h"


#include <vtkWeakPointer.h>

class QPushButton;
class vtkObject;
class vtkRenderWindowInteractor;

class pqBEHullMarkerPropertyWidget : public pqHandlePropertyWidget
{
  Q_OBJECT
  typedef pqHandlePropertyWidget Superclass;

public:
  pqBEHullMarkerPropertyWidget(
    vtkSMProxy* proxy, vtkSMPropertyGroup* smgroup, QWidget* parent = nullptr);
  ~pqBEHullMarkerPropertyWidget() override;

  void deselect() override;

  /**
   * Picks the hull at display position (x, y) (pixels, origin bottom left, as VTK's
   * interactor reports them) and, when the hull is under it, moves the marker there.
   * Returns true when the marker moved.
   */
  bool placeMarkerAt(int x, int y);

private Q_SLOTS:
  void setArmed(bool armed);
  void watchView(pqView* view);

private: // NOLINT(readability-redundant-access-specifiers)
  static void forwardEvent(vtkObject*, unsigned long eventId, void* self, void*);
  void onPress();
  void onRelease();

  Q_DISABLE_COPY(pqBEHullMarkerPropertyWidget);
  void unwatch();

  QPushButton* PlaceButton = nullptr;
  vtkWeakPointer<vtkRenderWindowInteractor> Interactor;
  unsigned long PressObserver = 0;
  unsigned long ReleaseObserver = 0;
  int PressPosition[2] = { 0, 0 };
  bool Pressed = false;
};

#endif
