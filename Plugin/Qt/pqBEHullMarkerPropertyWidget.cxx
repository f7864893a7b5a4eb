// SPDX-License-Identifier: BSD-3-Clause
#include "pqBEHullMarkerPropertyWidget.h"

#include "pqRenderView.h"
#include "pqUndoStack.h"

#include <vtkCallbackCommand.h>
#include <vtkCollection.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSMPropertyGroup.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxy.h>
#include <vtkSMRenderViewProxy.h>
#include <vtkSMSessionProxyManager.h>
#include <vtkSMSourceProxy.h>
#include <vtkSmartPointer.h>

#include <QGridLayout>
#include <QPointer>
#include <QPushButton>
#include <QTimer>

#include <cstdlib>

namespace
{
// A press and release closer than this (pixels) is a click; anything longer is a camera drag.
constexpr int ClickTolerance = 3;
constexpr int MarkerMode = 1; // CutawayMode "Marker" (ServerManager XML)
}

//-----------------------------------------------------------------------------
pqBEHullMarkerPropertyWidget::pqBEHullMarkerPropertyWidget(
  vtkSMProxy* smproxy, vtkSMPropertyGroup* smgroup, QWidget* parentObject)
  : Superclass(smproxy, smgroup, parentObject)
{
  this->PlaceButton = new QPushButton(tr("Click to Place on Hull"), this);
  this->PlaceButton->setObjectName("BEPlaceMarkerByClick");
  this->PlaceButton->setCheckable(true);
  this->PlaceButton->setToolTip(tr("While on, a left click on the hull in the render view "
                                   "moves the marker to the surface point under the cursor "
                                   "(and turns the Marker cutaway on). Dragging still rotates."));
  if (auto* grid = qobject_cast<QGridLayout*>(this->layout()))
  {
    grid->addWidget(this->PlaceButton, grid->rowCount(), 0, 1, grid->columnCount());
  }
  else if (this->layout())
  {
    this->layout()->addWidget(this->PlaceButton);
  }
  QObject::connect(this->PlaceButton, &QPushButton::toggled, this,
    &pqBEHullMarkerPropertyWidget::setArmed);
  QObject::connect(this, &pqPropertyWidget::viewChanged, this,
    &pqBEHullMarkerPropertyWidget::watchView);
}

//-----------------------------------------------------------------------------
pqBEHullMarkerPropertyWidget::~pqBEHullMarkerPropertyWidget()
{
  this->unwatch();
}

//-----------------------------------------------------------------------------
void pqBEHullMarkerPropertyWidget::deselect()
{
  // another source became active: its clicks are not for this hull
  this->PlaceButton->setChecked(false);
  this->Superclass::deselect();
}

//-----------------------------------------------------------------------------
void pqBEHullMarkerPropertyWidget::setArmed(bool armed)
{
  if (armed)
  {
    this->watchView(this->view());
  }
  else
  {
    this->unwatch();
  }
}

//-----------------------------------------------------------------------------
void pqBEHullMarkerPropertyWidget::unwatch()
{
  if (this->Interactor)
  {
    this->Interactor->RemoveObserver(this->PressObserver);
    this->Interactor->RemoveObserver(this->ReleaseObserver);
  }
  this->Interactor = nullptr;
  this->PressObserver = this->ReleaseObserver = 0;
  this->Pressed = false;
}

//-----------------------------------------------------------------------------
void pqBEHullMarkerPropertyWidget::watchView(pqView* view)
{
  this->unwatch();
  auto* rview = qobject_cast<pqRenderView*>(view);
  if (!this->PlaceButton->isChecked() || !rview || !rview->getRenderViewProxy())
  {
    return;
  }
  vtkRenderWindowInteractor* iren = rview->getRenderViewProxy()->GetInteractor();
  if (!iren)
  {
    return;
  }
  this->Interactor = iren;
  // Plain observers with a priority above the interactor style and the 3D widgets: the
  // press is seen even when a widget takes the drag. Nothing is aborted, so the camera and
  // the widgets behave as usual.
  vtkNew<vtkCallbackCommand> forward;
  forward->SetClientData(this);
  forward->SetCallback(&pqBEHullMarkerPropertyWidget::forwardEvent);
  this->PressObserver = iren->AddObserver(vtkCommand::LeftButtonPressEvent, forward, 1.0f);
  this->ReleaseObserver = iren->AddObserver(vtkCommand::LeftButtonReleaseEvent, forward, 1.0f);
}

//-----------------------------------------------------------------------------
void pqBEHullMarkerPropertyWidget::forwardEvent(vtkObject*, unsigned long eventId, void* self, void*)
{
  // the observers are removed in unwatch(), which the destructor calls
  auto* widget = static_cast<pqBEHullMarkerPropertyWidget*>(self);
  if (eventId == vtkCommand::LeftButtonPressEvent)
  {
    widget->onPress();
  }
  else
  {
    widget->onRelease();
  }
}

//-----------------------------------------------------------------------------
void pqBEHullMarkerPropertyWidget::onPress()
{
  vtkRenderWindowInteractor* iren = this->Interactor;
  if (!iren)
  {
    return;
  }
  this->Pressed = !iren->GetShiftKey() && !iren->GetControlKey() && !iren->GetAltKey();
  iren->GetEventPosition(this->PressPosition);
}

//-----------------------------------------------------------------------------
void pqBEHullMarkerPropertyWidget::onRelease()
{
  vtkRenderWindowInteractor* iren = this->Interactor;
  if (!iren || !this->Pressed)
  {
    return;
  }
  this->Pressed = false;
  int pos[2];
  iren->GetEventPosition(pos);
  if (std::abs(pos[0] - this->PressPosition[0]) > ClickTolerance ||
    std::abs(pos[1] - this->PressPosition[1]) > ClickTolerance)
  {
    return; // a camera drag
  }
  // Pick after the interactor has finished this event (its end-of-interaction render).
  const int x = pos[0], y = pos[1];
  QPointer<pqBEHullMarkerPropertyWidget> self(this);
  QTimer::singleShot(0, this, [self, x, y]() {
    if (self)
    {
      self->placeMarkerAt(x, y);
    }
  });
}

//-----------------------------------------------------------------------------
bool pqBEHullMarkerPropertyWidget::placeMarkerAt(int x, int y)
{
  auto* rview = qobject_cast<pqRenderView*>(this->view());
  vtkSMProxy* repr = this->proxy();
  if (!rview || !repr || !this->isSelected() ||
    vtkSMPropertyHelper(repr, "Visibility", true).GetAsInt() == 0)
  {
    return false;
  }
  vtkSMRenderViewProxy* rvp = rview->getRenderViewProxy();
  int region[4] = { x, y, x, y };
  vtkNew<vtkCollection> reps;
  vtkNew<vtkCollection> selections;
  if (!rvp->SelectSurfaceCells(region, reps, selections, false) ||
    reps->GetNumberOfItems() < 1 || selections->GetNumberOfItems() < 1 ||
    reps->GetItemAsObject(0) != repr)
  {
    return false; // the front-most surface under the cursor is not this hull
  }

  // The ray through the pixel, from the near to the far clipping plane.
  vtkRenderer* ren = rvp->GetRenderer();
  double ends[2][3];
  for (int k = 0; k < 2; ++k)
  {
    ren->SetDisplayPoint(x, y, k);
    ren->DisplayToWorld();
    const double* w = ren->GetWorldPoint();
    for (int i = 0; i < 3; ++i)
    {
      ends[k][i] = w[i] / w[3];
    }
  }

  // Intersect it with the selected cell where the data lives.
  vtkSMPropertyHelper input(repr, "Input");
  vtkSmartPointer<vtkSMProxy> helper;
  helper.TakeReference(rvp->GetSessionProxyManager()->NewProxy("misc", "PickingHelper"));
  if (!helper)
  {
    return false;
  }
  vtkSMPropertyHelper(helper, "Input").Set(input.GetAsProxy(0), input.GetOutputPort(0));
  vtkSMPropertyHelper(helper, "Selection").Set(vtkSMProxy::SafeDownCast(selections->GetItemAsObject(0)));
  vtkSMPropertyHelper(helper, "PointA").Set(ends[0], 3);
  vtkSMPropertyHelper(helper, "PointB").Set(ends[1], 3);
  vtkSMPropertyHelper(helper, "SnapOnMeshPoint").Set(0);
  helper->UpdateVTKObjects();
  helper->UpdateProperty("Update", 1);
  vtkSMPropertyHelper hit(helper, "Intersection");
  hit.UpdateValueFromServer();
  double p[3];
  hit.Get(p, 3);

  BEGIN_UNDO_SET(tr("Place Hull Marker"));
  vtkSMPropertyHelper(repr, "MarkerPosition").Set(p, 3);
  vtkSMPropertyHelper mode(repr, "CutawayMode");
  if (mode.GetAsInt() == 0)
  {
    mode.Set(MarkerMode);
  }
  repr->UpdateVTKObjects();
  END_UNDO_SET();
  rview->render();
  return true;
}
