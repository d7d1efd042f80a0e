<!-- expect: unknown_sensor.xml:3:19: unknown sensor plugin `radiancemeter` (supported -->
<scene version="3.0.0">
    <sensor type="radiancemeter"/>
    <shape type="sphere"/>
</scene>
